#!/usr/bin/python3
"""Writes pairs of PNG files that hold the same picture: KIND_ref.png (8-bit RGB, not interlaced)
and KIND.png in another legal encoding (Adam7 interlace, palette, grey of 1 to 16 bits, alpha,
16-bit channels), for the test that `wcsph compare` finds each pair identical. The encoder is
written out here (zlib from the standard library) so that every kind is made exactly as the PNG
specification (ISO/IEC 15948) lays it out. Also writes bomb.png: a 20000 x 20000 header in a file
of under 100 bytes. Usage: png_kinds.py FOLDER"""
import struct
import sys
import zlib

W, H = 37, 23  # odd sizes: every Adam7 pass has a partial block
ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def pack_row(samples, depth):
    """Samples (ints) of one row packed at `depth` bits, big-endian as PNG stores them."""
    if depth == 8:
        return bytes(samples)
    if depth == 16:
        return b"".join(struct.pack(">H", s) for s in samples)
    out, acc, bits = bytearray(), 0, 0
    for s in samples:
        acc = (acc << depth) | s
        bits += depth
        if bits == 8:
            out.append(acc)
            acc, bits = 0, 0
    if bits:
        out.append(acc << (8 - bits))
    return bytes(out)


def write_png(path, pixels, color_type, depth, channels, interlace=False, extra=b""):
    """pixels[y][x] is a tuple of `channels` samples."""
    def rows(xs, ys, xstep, ystep):
        data = bytearray()
        cols = range(xs, W, xstep)
        if not cols:
            return data
        for y in range(ys, H, ystep):
            flat = [s for x in cols for s in pixels[y][x]]
            data += b"\0" + pack_row(flat, depth)
        return data

    raw = bytearray()
    if interlace:
        for p in ADAM7:
            raw += rows(*p)
    else:
        raw = rows(0, 0, 1, 1)
    ihdr = struct.pack(">IIBBBBB", W, H, depth, color_type, 0, 0, 1 if interlace else 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra +
                chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def main(folder):
    def colour(x, y):
        return ((x * 7) % 256, (y * 11) % 256, ((x + y) * 5) % 256)

    rgb = [[colour(x, y) for x in range(W)] for y in range(H)]
    kinds = {
        "adam7_rgb8": (rgb, lambda: write_png(f"{folder}/adam7_rgb8.png", rgb, 2, 8, 3, True)),
        "rgb16": (rgb, lambda: write_png(f"{folder}/rgb16.png",
                                         [[tuple(s * 257 for s in p) for p in r] for r in rgb], 2, 16, 3)),
        "adam7_rgba16": (rgb, lambda: write_png(
            f"{folder}/adam7_rgba16.png",
            [[tuple(s * 257 for s in p) + (65535,) for p in r] for r in rgb], 6, 16, 4, True)),
        "rgba8": (rgb, lambda: write_png(f"{folder}/rgba8.png",
                                         [[p + (200,) for p in r] for r in rgb], 6, 8, 4)),
    }
    # A palette picture: at most 16 colours, written with 4-bit and 8-bit indices.
    palette = [((i * 37) % 256, (i * 91) % 256, (i * 53) % 256) for i in range(16)]
    index = [[(x // 3 + y // 2) % 16 for x in range(W)] for y in range(H)]
    pal_rgb = [[palette[i] for i in r] for r in index]
    plte = chunk(b"PLTE", b"".join(bytes(c) for c in palette))
    trns = chunk(b"tRNS", bytes(range(0, 256, 16)))
    kinds["palette4"] = (pal_rgb, lambda: write_png(f"{folder}/palette4.png",
                                                    [[(i,) for i in r] for r in index], 3, 4, 1, False, plte))
    kinds["adam7_palette8_trns"] = (pal_rgb, lambda: write_png(
        f"{folder}/adam7_palette8_trns.png", [[(i,) for i in r] for r in index], 3, 8, 1, True,
        plte + trns))
    # Grey pictures whose levels each depth holds exactly.
    for depth in (1, 2, 4, 8, 16):
        top = (1 << depth) - 1
        step = 257 if depth == 16 else 1  # 16-bit levels that 8 bits hold exactly
        level = [[(x * 3 + y * 5) % min(top + 1, 256) * step for x in range(W)] for y in range(H)]
        to8 = [[(v * 255 // top if depth <= 8 else v // 257,) * 3 for v in r] for r in level]
        for interlace in (False, True):
            name = f"{'adam7_' if interlace else ''}grey{depth}"
            kinds[name] = (to8, (lambda n=name, lv=level, d=depth, i=interlace:
                                 write_png(f"{folder}/{n}.png", [[(v,) for v in r] for r in lv], 0, d, 1, i)))
    level = [[(x * 9 + y) % 256 for x in range(W)] for y in range(H)]
    kinds["grey_alpha8"] = ([[(v,) * 3 for v in r] for r in level],
                            lambda: write_png(f"{folder}/grey_alpha8.png",
                                              [[(v, 128) for v in r] for r in level], 4, 8, 2))
    for name, (reference, write) in kinds.items():
        write_png(f"{folder}/{name}_ref.png", reference, 2, 8, 3)
        write()
    # The header claims 20000 x 20000 RGB (1.2 GB) in a file of under 100 bytes.
    with open(f"{folder}/bomb.png", "wb") as f:
        ihdr = struct.pack(">IIBBBBB", 20000, 20000, 8, 2, 0, 0, 0)
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
                chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))
    print("\n".join(kinds))


if __name__ == "__main__":
    main(sys.argv[1])
