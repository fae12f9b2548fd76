#!/usr/bin/env python3
"""Writes tests/resources/furniture/fixture.sh3f: a tiny Sweet Home 3D catalogue for the tests.

Four low-poly models under the ids of real BlendSwap-CC-0 models (bed, cot, toilet, fridge), so the
production furniture table (resources/furniture_classes.json) draws them; every other class
falls back to its box. OBJs are y-up, in cm, not centred, front towards +z, as the real ones.
The properties exercise the parser: a \\u escape, a line continuation, a modelRotation, a
transparent material (dropped) and a texture. Deterministic bytes (fixed zip timestamps).

    python3 scripts/make-furniture-fixture.py      # from the repository root
"""
import os
import struct
import zipfile
import zlib

OUT = os.path.join(os.path.dirname(__file__), "..", "tests", "resources", "furniture", "fixture.sh3f")


def png(width, height, pixel):
    """A minimal RGB PNG; pixel(x, y) -> (r, g, b)."""
    raw = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


class Obj:
    """Axis-aligned boxes (cm) grouped by material, with per-face UVs."""
    def __init__(self, mtllib):
        self.lines = ["# toponav test fixture", "mtllib " + mtllib]
        self.nv = 0

    def box(self, material, x0, y0, z0, x1, y1, z1):
        self.lines.append("usemtl " + material)
        base = self.nv
        for z in (z0, z1):
            for y in (y0, y1):
                for x in (x0, x1):
                    self.lines.append("v %g %g %g" % (x, y, z))
        self.nv += 8
        for uv in ((0, 0), (1, 0), (1, 1), (0, 1)):
            self.lines.append("vt %g %g" % uv)
        t = len([l for l in self.lines if l.startswith("vt ")]) - 3
        def v(i):
            return base + i + 1
        for a, b, c, d in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
            self.lines.append("f %d/%d %d/%d %d/%d %d/%d" % (v(a), t, v(b), t + 1, v(c), t + 2, v(d), t + 3))

    def text(self):
        return "\n".join(self.lines) + "\n"


def mtl(materials):
    out = []
    for name, kd, extra in materials:
        out += ["newmtl " + name, "Kd %g %g %g" % kd] + extra + [""]
    return "\n".join(out)


def main():
    files = {}
    bed = Obj("bed.mtl")                        # 140 x 60 x 200 cm, headboard at the back (-z)
    bed.box("frame", -170, 0, -100, -30, 35, 100)
    bed.box("cover", -168, 35, -90, -32, 50, 98)
    bed.box("frame", -170, 0, -100, -30, 60, -92)
    files["fixture/bed/bed.obj"] = bed.text()
    files["fixture/bed/bed.mtl"] = mtl([("frame", (0.45, 0.3, 0.2), []), ("cover", (0.9, 0.9, 0.9), ["map_Kd cover.png"])])
    files["fixture/bed/cover.png"] = png(8, 8, lambda x, y: (40 + 25 * x, 90, 200 - 20 * y))
    cot = Obj("cot.mtl")                        # 60 x 75 x 85 cm: the bed's fallback for small rooms
    cot.box("wood", -30, 0, -42, 30, 75, 42)
    files["fixture/cot/cot.obj"] = cot.text()
    files["fixture/cot/cot.mtl"] = mtl([("wood", (0.7, 0.55, 0.35), [])])
    toilet = Obj("toilet.mtl")                  # 40 x 80 x 65 cm, tank at the back
    toilet.box("porcelain", -20, 0, 0, 20, 40, 65)
    toilet.box("porcelain", -20, 40, 0, 20, 80, 15)
    files["fixture/toilet/toilet.obj"] = toilet.text()
    files["fixture/toilet/toilet.mtl"] = mtl([("porcelain", (0.95, 0.95, 0.95), [])])
    fridge = Obj("fridge.mtl")                  # 70 x 180 x 70 cm, handle at the front (+z)
    fridge.box("steel", -35, 0, -35, 35, 180, 30)
    fridge.box("handle", 20, 90, 30, 25, 150, 35)
    fridge.box("glass", -30, 60, -30, 30, 61, 25)
    files["fixture/fridge/fridge.obj"] = fridge.text()
    files["fixture/fridge/fridge.mtl"] = mtl([("steel", (0.8, 0.8, 0.82), []), ("handle", (0.2, 0.2, 0.2), []),
                                              ("glass", (0.6, 0.8, 0.9), ["d 0.2"])])
    props = """# toponav test fixture: a tiny Sweet Home 3D furniture catalogue
id=toponav#fixture
name=toponav fixture
license=Public domain
! an exclamation-mark comment

id#1=Blend Swap CC-0#bed1
name#1=Fixture bed
category#1=Bedroom
model#1=/fixture/bed/bed.obj
width#1=140
depth#1=200
height#1=60
creator#1=toponav tests

id#2=Blend Swap CC-0#toiletsUnit
name#2=Fixture toilet \\u00e9
category#2=Bath\\
  room
model#2=/fixture/toilet/toilet.obj
width#2=40
depth#2=65
height#2=80
creator#2=toponav tests

id#3=Blend Swap CC-0#refrigerator
name#3=Fixture fridge
category#3=Kitchen
model#3=/fixture/fridge/fridge.obj
width#3=70
depth#3=70
height#3=180
modelRotation#3=1 0 0 0 1 0 0 0 1
creator#3=toponav tests

id#4=Blend Swap CC-0#babyRockingBed
name#4=Fixture cot
category#4=Bedroom
model#4=/fixture/cot/cot.obj
width#4=60
depth#4=85
height#4=75
creator#4=toponav tests

name#5=entry without a model is skipped
"""
    files["PluginFurnitureCatalog.properties"] = props
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with zipfile.ZipFile(OUT, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(files):
            info = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            data = files[name]
            z.writestr(info, data if isinstance(data, bytes) else data.encode("latin-1"))
    print("wrote", os.path.normpath(OUT), os.path.getsize(OUT), "bytes")


if __name__ == "__main__":
    main()
