//! Images: premultiplied RGBA pixels, row 0 at the top, and their file formats.
