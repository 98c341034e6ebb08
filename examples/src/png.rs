//! A small RGB raster written as PNG by the `png` crate.
//!
//! Rows use PNG's `Sub` filter (each byte minus the one a pixel to its left): a uniform
//! background and uniformly coloured disks become runs of zeros, which deflate shrinks from
//! a few megabytes stored to tens of kilobytes.

use std::path::Path;

/// An RGB image.
#[derive(Debug, Clone)]
pub struct Image {
    width: usize,
    height: usize,
    pixels: Vec<[u8; 3]>,
}

impl Image {
    /// A `width` × `height` image filled with `background`.
    #[must_use]
    pub fn new(width: usize, height: usize, background: [u8; 3]) -> Self {
        Self {
            width,
            height,
            pixels: vec![background; width * height],
        }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Sets a pixel; (0, 0) is the top-left corner; outside pixels are ignored.
    pub fn set(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.pixels[y as usize * self.width + x as usize] = colour;
        }
    }

    /// The pixel at (x, y).
    #[must_use]
    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        self.pixels[y * self.width + x]
    }

    /// Fills a disk of radius `r` pixels centred at (cx, cy); at least one pixel.
    pub fn disk(&mut self, cx: f64, cy: f64, r: f64, colour: [u8; 3]) {
        let r = r.max(0.5);
        let (x0, x1) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
        let (y0, y1) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    self.set(x, y, colour);
                }
            }
        }
        self.set(cx.floor() as i64, cy.floor() as i64, colour);
    }

    /// The PNG file's bytes.
    ///
    /// # Errors
    /// The encoder's, e.g. for an empty image or one wider than PNG allows.
    pub fn encode(&self) -> Result<Vec<u8>, png::EncodingError> {
        let mut out = Vec::new();
        let width = u32::try_from(self.width).unwrap_or(u32::MAX);
        let height = u32::try_from(self.height).unwrap_or(u32::MAX);
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_filter(png::Filter::Sub);
        encoder.set_compression(png::Compression::High);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(self.pixels.as_flattened())?;
        writer.finish()?;
        Ok(out)
    }

    /// Writes the image as PNG.
    ///
    /// # Errors
    /// The image cannot be encoded or the file cannot be written.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let bytes = self.encode().map_err(std::io::Error::other)?;
        std::fs::write(path, bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_to_the_same_pixels() {
        let mut image = Image::new(37, 23, [250, 250, 250]);
        image.disk(10.0, 11.0, 6.0, [200, 30, 40]);
        image.set(36, 22, [1, 2, 3]);
        image.set(40, 0, [9, 9, 9]); // outside: ignored
        let bytes = image.encode().unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buffer).unwrap();
        assert_eq!((info.width, info.height), (37, 23));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let decoded: Vec<[u8; 3]> = buffer[..info.buffer_size()]
            .chunks(3)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        assert_eq!(decoded, image.pixels);
        // The disk's centre and a pixel past its radius, by the geometry alone.
        assert_eq!(image.get(10, 11), [200, 30, 40]);
        assert_eq!(image.get(10, 18), [250, 250, 250]);
        assert_eq!(image.get(36, 22), [1, 2, 3]);
    }

    #[test]
    fn an_empty_image_is_an_error_not_a_panic() {
        assert!(Image::new(0, 5, [0; 3]).encode().is_err());
    }
}
