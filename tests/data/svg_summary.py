#!/usr/bin/env python3
"""Parses an SVG file as XML (xml.etree: a malformed file fails here) and prints a summary as
JSON: the root's size, the count of each element, every <text>'s content, and each <image>'s
place with whether its data URI decodes to a PNG of that many pixels."""
import base64
import json
import struct
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
XLINK = "{http://www.w3.org/1999/xlink}href"

root = ET.parse(sys.argv[1]).getroot()
if root.tag != SVG + "svg":
    sys.exit("root element is %s, expected svg" % root.tag)
counts, texts, images = {}, [], []
for e in root.iter():
    tag = e.tag.replace(SVG, "")
    counts[tag] = counts.get(tag, 0) + 1
    if tag == "text":
        texts.append({"text": e.text or "", "x": float(e.get("x")), "y": float(e.get("y"))})
    if tag == "image":
        href = e.get(XLINK) or e.get("href") or ""
        prefix = "data:image/png;base64,"
        png = base64.b64decode(href[len(prefix):]) if href.startswith(prefix) else b""
        ok = png[:8] == b"\x89PNG\r\n\x1a\n"
        w, h = struct.unpack(">II", png[16:24]) if ok else (0, 0)
        images.append({"x": float(e.get("x")), "y": float(e.get("y")),
                       "width": float(e.get("width")), "height": float(e.get("height")),
                       "png": ok, "png_width": w, "png_height": h})
print(json.dumps({"width": float(root.get("width")), "height": float(root.get("height")),
                  "counts": counts, "texts": texts, "images": images}))
