#!/usr/bin/env python3
"""Renders characters in a font, for measuring stroke extraction on images not drawn from the prior.

    /usr/bin/python3 bench/strokes/font_images.py --data DIR --out OUT [--font FILE] [--size 256]

For every <hex>.json of DIR (hanzi-writer-data documents named by code point) writes OUT/<hex>.png:
the character in the font (default LXGW WenKai Regular, Debian fonts-lxgw-wenkai), black on white,
8-bit gray, size x size, its ink box centred and scaled to 80 % of the side (the renders of the
prior fill about that much). LXGW WenKai is independent of the prior (Make Me a Hanzi comes from
Arphic fonts), so these images test an extractor on writing the prior was not made from.
"""
import argparse
import pathlib

from PIL import Image, ImageDraw, ImageFont


def render(ch, font_file, size):
    big = 4 * size
    font = ImageFont.truetype(font_file, big)
    canvas = Image.new("L", (2 * big, 2 * big), 255)
    ImageDraw.Draw(canvas).text((big // 2, big // 2), ch, font=font, fill=0)
    box = Image.eval(canvas, lambda v: 255 - v).getbbox()
    if box is None:
        raise SystemExit(f"font_images: {font_file} has no glyph for {ch!r}")
    glyph = canvas.crop(box)
    scale = 0.8 * size / max(glyph.width, glyph.height)
    glyph = glyph.resize((max(1, round(glyph.width * scale)), max(1, round(glyph.height * scale))), Image.LANCZOS)
    out = Image.new("L", (size, size), 255)
    out.paste(glyph, ((size - glyph.width) // 2, (size - glyph.height) // 2))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True, help="folder of <hex>.json")
    ap.add_argument("--out", required=True)
    ap.add_argument("--font", default="/usr/share/fonts/truetype/lxgw-wenkai/LXGWWenKai-Regular.ttf")
    ap.add_argument("--size", type=int, default=256)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    n = 0
    for doc in sorted(pathlib.Path(a.data).glob("*.json")):
        try:
            ch = chr(int(doc.stem, 16))
        except ValueError:
            continue
        render(ch, a.font, a.size).save(out / f"{doc.stem}.png")
        n += 1
    print(f"font_images: {n} images in {out}")


if __name__ == "__main__":
    main()
