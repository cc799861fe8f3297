#!/usr/bin/env python3
"""Plots PRT relative L2 error against wavelet terms from `envylight bench --json` output.

usage: scripts/plot_prt_error.py BENCH.json OUT.png

Standard library only (zlib + struct write the PNG): one line per map, log-scaled error,
terms on a log axis, with a small built-in digit font for the tick labels.
"""
import json
import math
import struct
import sys
import zlib

W, H = 640, 400
LEFT, RIGHT, TOP, BOTTOM = 70, 20, 20, 50
COLOURS = {"sunset": (230, 120, 30), "forest": (40, 150, 60), "interior": (60, 90, 200)}

# 3×5 glyphs for tick labels: digits, '%', '.', and the letters of the axis titles.
FONT = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001001001001",
    "8": "111101111101111", "9": "111101111001111", "%": "101001010100101", ".": "000000000000010",
    "t": "010111010010011", "e": "111101111100111", "r": "000111100100100", "m": "000111111101101",
    "s": "011100010001110", "o": "000111101101111", " ": "000000000000000",
}


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    data = json.load(open(argv[1]))
    by_map = data["prt_rel_error_by_map"]
    pixels = [[(255, 255, 255)] * W for _ in range(H)]

    def put(x, y, c):
        if 0 <= x < W and 0 <= y < H:
            pixels[y][x] = c

    def text(x, y, s, c=(0, 0, 0), scale=2):
        for ch in s:
            glyph = FONT.get(ch, FONT[" "])
            for i, bit in enumerate(glyph):
                if bit == "1":
                    for dy in range(scale):
                        for dx in range(scale):
                            put(x + (i % 3) * scale + dx, y + (i // 3) * scale + dy, c)
            x += 4 * scale

    def line(x0, y0, x1, y1, c, width=1):
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
        for k in range(n + 1):
            t = k / n
            x, y = x0 + (x1 - x0) * t, y0 + (y1 - y0) * t
            for d in range(-(width // 2), width // 2 + 1):
                put(int(round(x)), int(round(y + d)), c)

    terms = sorted({int(t) for m in by_map.values() for t in m})
    errors = [e for m in by_map.values() for e in m.values() if e > 0]
    lx0, lx1 = math.log10(terms[0]) - 0.1, math.log10(terms[-1]) + 0.1
    ly0, ly1 = math.floor(math.log10(min(errors) * 100)), math.ceil(math.log10(max(errors) * 100))
    px = lambda t: LEFT + (math.log10(t) - lx0) / (lx1 - lx0) * (W - LEFT - RIGHT)
    py = lambda e: TOP + (ly1 - math.log10(e * 100)) / (ly1 - ly0) * (H - TOP - BOTTOM)

    line(LEFT, TOP, LEFT, H - BOTTOM, (0, 0, 0))
    line(LEFT, H - BOTTOM, W - RIGHT, H - BOTTOM, (0, 0, 0))
    for decade in range(ly0, ly1 + 1):
        y = py(10 ** decade / 100)
        line(LEFT, y, W - RIGHT, y, (220, 220, 220))
        label = ("%g" % (10 ** decade)) + "%"
        text(LEFT - 8 - 8 * len(label), int(y) - 5, label)
    for t in terms:
        x = px(t)
        line(x, TOP, x, H - BOTTOM, (235, 235, 235))
        text(int(x) - 4 * len(str(t)), H - BOTTOM + 8, str(t))
    text(W // 2 - 40, H - 18, "terms")
    text(8, 4, "error")
    y1 = py(0.01)  # the 1% target
    for x in range(LEFT, W - RIGHT, 6):
        put(x, int(y1), (200, 0, 0))
    for name, series in by_map.items():
        pts = sorted((int(t), e) for t, e in series.items() if e > 0)
        c = COLOURS.get(name, (100, 100, 100))
        for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
            line(px(t0), py(e0), px(t1), py(e1), c, width=3)
        for t, e in pts:
            for dy in range(-3, 4):
                for dx in range(-3, 4):
                    put(int(px(t)) + dx, int(py(e)) + dy, c)

    raw = b"".join(b"\0" + bytes(v for p in row for v in p) for row in pixels)
    chunk = lambda tag, body: struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(argv[2], "wb").write(png)


if __name__ == "__main__":
    main(sys.argv)
