"""PNG files: their pixels, and an independent check that one is whole."""

import struct
import zlib


def read_png(path):
    """The pixels of a PNG as VTK reads them: (W * H, channels) uint8, bottom row first."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(str(path))
    reader.Update()
    return numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).copy()


def png_is_complete(path):
    """An independent check that a PNG is whole: signature, every chunk's CRC, IHDR first, IEND
    last with nothing after it, and image data that inflates to exactly the rows IHDR announces."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    position, header, compressed = 8, None, b""
    while position + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[position : position + 8])
        body = data[position + 8 : position + 8 + length]
        crc = data[position + 8 + length : position + 12 + length]
        if len(body) != length or len(crc) != 4 or zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
            return False
        position += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            compressed += body
        elif kind == b"IEND":
            if header is None or position != len(data) or header[2] != 8 or header[6] != 0:
                return False
            width, height, _, color_type = header[:4]
            channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
            try:
                return len(zlib.decompress(compressed)) == height * (1 + width * channels)
            except zlib.error:
                return False
    return False
