"""Texture images written as they were read: their encoded bytes kept through a load and given back to
the exporters (which would re-encode them)."""

import contextlib
from io import BytesIO

#: Key in a texture image's ``info`` under which the file's own encoded bytes are kept.
ENCODED_TEXTURE = "sar_encoded"


def _remember_texture_bytes(material):
    """Keep the encoded bytes of a material's texture images, as read from the file.

    PIL drops them once a picture is decoded; ``info`` travels with every copy of the image.
    """
    for attribute in ("image", "baseColorTexture"):
        image = getattr(material, attribute, None)
        encoded = getattr(image, "fp", None)
        if image is not None and isinstance(encoded, BytesIO) and image.format:
            image.info[ENCODED_TEXTURE] = encoded.getvalue()


@contextlib.contextmanager
def _texture_bytes_kept():
    """While exporting, texture images read from a file write the file's own bytes.

    Exporters re-encode every image: a JPEG loses quality at each save, and a texture written
    next to its input would change that file. Within this block an image that
    :func:`_remember_texture_bytes` saw, still in its file's format (images derived from it
    by PIL have no format), writes its original bytes when asked for that format; every other
    image is encoded as usual. The exporters copy images into their own scenes, so the hook sits
    on ``PIL.Image.Image.save`` for the duration of the export.
    """
    from PIL import Image

    plain = Image.Image.save

    def save(self, fp, format=None, **params):
        data = self.info.get(ENCODED_TEXTURE)
        kind = (self.format or "").upper()
        asked = str(format or kind).upper().replace("JPG", "JPEG")
        if data is None or not kind or asked != kind or params or not hasattr(fp, "write"):
            return plain(self, fp, format, **params)
        fp.write(data)

    Image.Image.save = save
    try:
        yield
    finally:
        Image.Image.save = plain
