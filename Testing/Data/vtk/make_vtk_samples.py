#!/usr/bin/env python3
"""Writes the VTK centreline samples of Testing/Data/vtk: one small tree in every flavour the VTK
reader takes, so that the tests can require that all of them read as the same scene.

The tree is laid out as VMTK's vmtkcenterlines lays out a coronary centreline: two lines from the
inlet to two outlets that share their first stretch (the same points, repeated in each line), a
`MaximumInscribedSphereRadius` point array, other point arrays beside it, in the scanner's
coordinates far from the isocentre, and one point repeated as real files have them. Run it from
this folder; it uses only the Python standard library (struct, zlib, base64)."""

import base64
import math
import struct
import zlib

# The shared stretch, then each branch (x, y, z, r) in mm, about 190 mm from the isocentre.
ORIGIN = (-42.0, 165.0, -88.0)
trunk = [(ORIGIN[0] + 2.0 * k, ORIGIN[1] + 0.4 * k * k / 10, ORIGIN[2] + 0.5 * k, 1.8 - 0.02 * k) for k in range(8)]
branch_a = [(trunk[-1][0] + 2.0 * k, trunk[-1][1] + 1.5 * k, trunk[-1][2] + 0.2 * k, 1.5 - 0.05 * k) for k in range(1, 9)]
branch_b = [(trunk[-1][0] + 1.5 * k, trunk[-1][1] - 1.2 * k, trunk[-1][2] - 0.6 * k, 1.2 - 0.04 * k) for k in range(1, 8)]
# VMTK stores every line's points in full: the trunk's points appear once per line.
line_a = trunk + branch_a
line_b = trunk + [branch_b[0]] + [branch_b[0]] + branch_b[1:]  # one repeated point
points = line_a + line_b
lines = [list(range(len(line_a))), list(range(len(line_a), len(points)))]
radius = [p[3] for p in points]
abscissa = []
for line in lines:
    s = 0.0
    for k, i in enumerate(line):
        if k > 0:
            a, b = points[line[k - 1]], points[i]
            s += math.dist(a[:3], b[:3])
        abscissa.append(s)


def legacy(binary, layout51):
    out = bytearray()
    out += b"# vtk DataFile Version 5.1\n" if layout51 else b"# vtk DataFile Version 4.2\n"
    out += b"vmtk centerlines sample\n"
    out += b"BINARY\n" if binary else b"ASCII\n"
    out += b"DATASET POLYDATA\n"

    def block(values, fmt, per_line=9):
        if binary:
            return struct.pack(">" + fmt * len(values), *values) + b"\n"
        text = ""
        for k in range(0, len(values), per_line):
            text += " ".join(repr(v) for v in values[k:k + per_line]) + "\n"
        return text.encode()

    out += b"POINTS %d double\n" % len(points)
    out += block([c for p in points for c in p[:3]], "d")
    if layout51:
        connectivity = [i for line in lines for i in line]
        offsets = [0]
        for line in lines:
            offsets.append(offsets[-1] + len(line))
        out += b"LINES %d %d\n" % (len(offsets), len(connectivity))
        out += b"OFFSETS vtktypeint64\n" + block(offsets, "q")
        out += b"CONNECTIVITY vtktypeint64\n" + block(connectivity, "q")
    else:
        cells = []
        for line in lines:
            cells += [len(line)] + line
        out += b"LINES %d %d\n" % (len(lines), len(cells))
        out += block(cells, "i")
    out += b"POINT_DATA %d\n" % len(points)
    out += b"FIELD FieldData 2\n"
    out += b"Abscissas 1 %d double\n" % len(points) + block(abscissa, "d")
    out += b"MaximumInscribedSphereRadius 1 %d double\n" % len(points) + block(radius, "d")
    out += b"CELL_DATA %d\n" % len(lines)
    out += b"SCALARS CenterlineIds int 1\nLOOKUP_TABLE default\n" + block([0, 1], "i")
    return bytes(out)


def vtp(mode, compressed=False, header="UInt32"):
    """mode: ascii, binary (inline base64) or appended (raw)."""
    hfmt = "Q" if header == "UInt64" else "I"
    arrays = []  # (element, attributes, values, struct format)
    connectivity = [i for line in lines for i in line]
    offsets = []
    for line in lines:
        offsets.append((offsets[-1] if offsets else 0) + len(line))

    def encoded(values, fmt):
        raw = struct.pack("<" + fmt * len(values), *values)
        if not compressed:
            return struct.pack("<" + hfmt, len(raw)), raw
        block = zlib.compress(raw)
        return struct.pack("<" + hfmt * 4, 1, len(raw), len(raw), len(block)), block

    appended = bytearray()

    def data_array(attrs, values, fmt, vtk_type):
        text = '<DataArray type="%s" %s' % (vtk_type, attrs)
        if mode == "ascii":
            return text + ' format="ascii">' + " ".join(repr(v) for v in values) + "</DataArray>"
        head, body = encoded(values, fmt)
        if mode == "binary":
            payload = base64.b64encode(head).decode() + base64.b64encode(body).decode() if compressed \
                else base64.b64encode(head + body).decode()
            return text + ' format="binary">' + payload + "</DataArray>"
        offset = len(appended)
        appended.extend(head + body)
        return text + ' format="appended" offset="%d"/>' % offset

    parts = []
    parts.append('<PointData Scalars="MaximumInscribedSphereRadius">')
    parts.append(data_array('Name="MaximumInscribedSphereRadius" NumberOfComponents="1"', radius, "d", "Float64"))
    parts.append(data_array('Name="Abscissas" NumberOfComponents="1"', abscissa, "d", "Float64"))
    parts.append("</PointData>")
    parts.append("<Points>")
    parts.append(data_array('Name="Points" NumberOfComponents="3"', [c for p in points for c in p[:3]], "f", "Float32")
                 if mode == "appended" else
                 data_array('Name="Points" NumberOfComponents="3"', [c for p in points for c in p[:3]], "d", "Float64"))
    parts.append("</Points>")
    parts.append("<Lines>")
    parts.append(data_array('Name="connectivity"', connectivity, "q", "Int64"))
    parts.append(data_array('Name="offsets"', offsets, "q", "Int64"))
    parts.append("</Lines>")
    head = '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="%s"%s>\n' % (
        header, ' compressor="vtkZLibDataCompressor"' if compressed else "")
    body = '<PolyData>\n<Piece NumberOfPoints="%d" NumberOfVerts="0" NumberOfLines="%d" NumberOfStrips="0" NumberOfPolys="0">\n' % (
        len(points), len(lines))
    body += "\n".join(parts) + "\n</Piece>\n</PolyData>\n"
    out = (head + body).encode()
    if mode == "appended":
        out += b'<AppendedData encoding="raw">\n_' + bytes(appended) + b"\n</AppendedData>\n"
    return out + b"</VTKFile>\n"


samples = {
    "centrelines-ascii.vtk": legacy(False, False),
    "centrelines-binary.vtk": legacy(True, False),
    "centrelines-51-ascii.vtk": legacy(False, True),
    "centrelines-ascii.vtp": vtp("ascii"),
    "centrelines-binary.vtp": vtp("binary"),
    "centrelines-binary-zlib.vtp": vtp("binary", compressed=True),
    "centrelines-appended-zlib-uint64.vtp": vtp("appended", compressed=True, header="UInt64"),
}
for name, data in samples.items():
    with open(name, "wb") as f:
        f.write(data)
