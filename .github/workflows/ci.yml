# The whole test suite (tools/test.sh: fmt, clippy, every crate's tests, the Python
# cross-checks, the validation suite with its JUnit report, the mutant catalogue, the fixtures).
name: CI
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
        with:
          components: rustfmt, clippy
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - uses: Swatinem/rust-cache@v2
      - run: bash tools/test.sh
      - name: JUnit reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: junit
          path: target/junit/*.xml
          if-no-files-found: ignore
