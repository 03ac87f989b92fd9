# A model for users' pipelines: a calibration of the suite's false-alarm rate over many seeds,
# split into a matrix of shards (`validate --calibrate --shard I/N`), joined by `snell merge`
# into exactly the report one machine would give. Any scheduler that runs N copies of a command
# (Slurm job arrays, Kubernetes indexed Jobs) does the same with its own index. The conformance
# jobs do the same for `conformance run --shard I/N` (each shard exports the suite itself: the
# export is deterministic, and `snell merge` refuses parts whose manifests differ).
name: Calibration
on:
  workflow_dispatch:
    inputs:
      seeds:
        description: Seeds in the whole calibration
        default: "400"
  schedule:
    - cron: "0 3 * * 0"
env:
  SHARDS: 4
  SEEDS: ${{ github.event.inputs.seeds || '400' }}
jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        index: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - run: cargo build --release
      - run: >
          target/release/snell validate --calibrate --seeds "$SEEDS"
          --shard ${{ matrix.index }}/$SHARDS --json part-${{ matrix.index }}.json
      - uses: actions/upload-artifact@v4
        with:
          name: part-${{ matrix.index }}
          path: part-${{ matrix.index }}.json
  merge:
    needs: shard
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - run: cargo build --release
      - uses: actions/download-artifact@v4
        with:
          pattern: part-*
          merge-multiple: true
      - run: >
          target/release/snell merge part-*.json -o calibration.json
          --junit calibration.xml --html calibration.html
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: calibration
          path: calibration.*
  conformance-shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        index: [1, 2, 3]
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - run: cargo build --release
      - run: target/release/snell conformance export conf -q
      - run: >
          target/release/snell conformance run conf --renderer snell -q
          --shard ${{ matrix.index }}/3 --json conf-${{ matrix.index }}.json
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: conf-${{ matrix.index }}
          path: conf-${{ matrix.index }}.json
  conformance-merge:
    needs: conformance-shard
    if: always()
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - run: cargo build --release
      - uses: actions/download-artifact@v4
        with:
          pattern: conf-*
          merge-multiple: true
      - run: >
          target/release/snell merge conf-*.json -o conformance.json
          --junit conformance.xml --html conformance.html
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: conformance
          path: conformance.*
