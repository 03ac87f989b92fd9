#!/usr/bin/env python3
"""Regenerate the binary inputs of the hostile corpus (tests/hostile/*/): hostile EXR, PNG
and .npy headers and meshes, derived from fixtures/ref/aa_1spp.exr. Standard library only.
Run from the repository root: python3 tests/hostile/make.py"""
import struct, zlib

H = 'tests/hostile'
exr = open('fixtures/ref/aa_1spp.exr', 'rb').read()

def box(name, x0, y0, x1, y1, data):
    key = name + b'\0box2i\0'
    i = data.find(key) + len(key) + 4
    return data[:i] + struct.pack('<4i', x0, y0, x1, y1) + data[i + 16:]

def w(path, data):
    open(f'{H}/{path}', 'wb').write(data)

# EXR: a small valid file whose header claims 200000 x 200000 pixels.
huge = box(b'dataWindow', 0, 0, 199999, 199999, exr)
w('exr/huge_window.exr', box(b'displayWindow', 0, 0, 199999, 199999, huge)[:8192])
w('exr/inverted_window.exr', box(b'dataWindow', 10, 10, 0, 0, exr))
w('exr/truncated.exr', exr[:len(exr) // 3])
flipped = bytearray(exr)
for k in range(len(exr) // 2, len(exr) // 2 + 64):
    flipped[k] ^= 0xFF
w('exr/byte_flipped.exr', bytes(flipped))
w('exr/magic_only.exr', exr[:8])
w('exr/ok.exr', exr)

# PNG: an IHDR claiming 100000 x 100000 RGB8 (valid CRC), no image data.
def chunk(t, body):
    return struct.pack('>I', len(body)) + t + body + struct.pack('>I', zlib.crc32(t + body))
sig = b'\x89PNG\r\n\x1a\n'
w('png/huge_ihdr.png', sig + chunk(b'IHDR', struct.pack('>IIBBBBB', 100000, 100000, 8, 2, 0, 0, 0)) + chunk(b'IEND', b''))
w('png/zero_width.png', sig + chunk(b'IHDR', struct.pack('>IIBBBBB', 0, 4, 8, 2, 0, 0, 0)) + chunk(b'IEND', b''))
raw = b''.join(b'\0' + bytes([40, 80, 120]) * 4 for _ in range(4))
good = sig + chunk(b'IHDR', struct.pack('>IIBBBBB', 4, 4, 8, 2, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
w('png/ok4.png', good)
w('png/truncated.png', good[:40])
# A 16-bit RGB PNG at the pixel limit (8192 x 8192, all black): decoding it for a diff needs
# 1152 MiB (384 MiB of samples, 768 MiB of f32 RGB), more than the corpus's 1 GiB cap allows.
row16 = b'\0' + bytes(8192 * 6)
w('png/limit_16bit.png', sig + chunk(b'IHDR', struct.pack('>IIBBBBB', 8192, 8192, 16, 2, 0, 0, 0))
  + chunk(b'IDAT', zlib.compress(row16 * 8192, 9)) + chunk(b'IEND', b''))

# .npy: version 1 headers.
def npy(header, payload=b''):
    h = header.encode()
    pad = 64 - (10 + len(h) + 1) % 64
    h = h + b' ' * pad + b'\n'
    return b'\x93NUMPY\x01\x00' + struct.pack('<H', len(h)) + h + payload
w('npy/huge_shape.npy', npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1099511627776, 8), }", b'\0' * 64))
w('npy/overflow_shape.npy', npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296), }"))
w('npy/wrong_dtype.npy', npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 8), }", b'\0' * 64))
w('npy/short_data.npy', npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4, 8), }", b'\0' * 32))
w('npy/header_len_past_end.npy', b'\x93NUMPY\x01\x00\xff\xff{')
w('npy/not_npy.npy', b'hello')
ray = struct.pack('<8f', 0.2, 0.2, -1, 0, 0, 1, 0, 1e30)
w('npy/one_ray.npy', npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 8), }", ray))

# OBJ: 3 vertices and 65 536 copies of one face (the quadratic-BVH case).
open(f'{H}/obj/coincident_65536.obj', 'w').write('v 0 0 0\nv 1 0 0\nv 0 1 0\n' + 'f 1 2 3\n' * 65536)
