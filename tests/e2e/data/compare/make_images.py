#!/usr/bin/env python3
"""Writes the inputs of the e2e `compare` conversion case from tests/data/iqa/ref_water.png with
the standard library only (zlib): the same picture as RGB, as gray + alpha (opaque), as RGBA
(opaque) and as 16-bit gray (value * 257), each of which inklearn converts back to exactly the
8-bit gray original; a truncated PNG; and a 128x128 crop (a size mismatch).
Run from the repository root: python3 tests/e2e/data/compare/make_images.py"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.join(HERE, "..", "..", "..", "data", "iqa", "ref_water.png")


def read_gray8(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour == 0 and interlace == 0, "expects 8-bit gray, not interlaced"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, rows, prev = zlib.decompress(idat), [], bytearray(width)
    for y in range(height):
        f, line = raw[y * (width + 1)], bytearray(raw[y * (width + 1) + 1:(y + 1) * (width + 1)])
        for x in range(width):
            a = line[x - 1] if x else 0
            b, c = prev[x], prev[x - 1] if x else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, rows


def write_png(path, width, height, depth, colour, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + r for r in rows)
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    open(path, "wb").write(png)
    return png


w, h, gray = read_gray8(SOURCE)
write_png(os.path.join(HERE, "water_rgb.png"), w, h, 8, 2, [bytes(v for g in r for v in (g, g, g)) for r in gray])
write_png(os.path.join(HERE, "water_gray_alpha.png"), w, h, 8, 4, [bytes(v for g in r for v in (g, 255)) for r in gray])
write_png(os.path.join(HERE, "water_rgba.png"), w, h, 8, 6, [bytes(v for g in r for v in (g, g, g, 255)) for r in gray])
write_png(os.path.join(HERE, "water_gray16.png"), w, h, 16, 0, [b"".join(struct.pack(">H", g * 257) for g in r) for r in gray])
write_png(os.path.join(HERE, "water_crop128.png"), 128, 128, 8, 0, [r[:128] for r in gray[:128]])
full = write_png(os.path.join(HERE, "truncated.png"), w, h, 8, 0, gray)
open(os.path.join(HERE, "truncated.png"), "wb").write(full[:len(full) // 2])
