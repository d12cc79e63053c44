//! Compositing of premultiplied RGBA images: the over operator and back-to-front order.
