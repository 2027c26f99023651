//! One line of the firmware's report, built in a fixed buffer without `core::fmt` (whose float
//! formatting keeps panic paths alive) and without any indexing that could panic. Numbers are
//! written as the hexadecimal bits of the IEEE-754 value: exact, so the host can compare them
//! bit for bit, and trivially panic-free.

/// The bytes of a line, at most [`Line::CAPACITY`]; what does not fit is dropped (and the
/// host's parser then rejects the line).
pub struct Line {
    bytes: [u8; Line::CAPACITY],
    len: usize,
}

/// A scalar printed by its bits: f32 as 8 hexadecimal digits, f64 as 16.
pub trait Bits: Copy {
    /// How the precision is named in the report.
    const NAME: &'static str;
    /// Hexadecimal digits of the bit pattern.
    const DIGITS: u32;
    /// The IEEE-754 bit pattern.
    fn bits(self) -> u64;
}

impl Bits for f32 {
    const NAME: &'static str = "f32";
    const DIGITS: u32 = 8;
    fn bits(self) -> u64 {
        u64::from(self.to_bits())
    }
}

impl Bits for f64 {
    const NAME: &'static str = "f64";
    const DIGITS: u32 = 16;
    fn bits(self) -> u64 {
        self.to_bits()
    }
}

impl Line {
    pub const CAPACITY: usize = 256;

    pub fn new() -> Line {
        Line {
            bytes: [0; Line::CAPACITY],
            len: 0,
        }
    }

    fn byte(&mut self, b: u8) {
        if let Some(slot) = self.bytes.get_mut(self.len) {
            *slot = b;
            self.len += 1;
        }
    }

    /// Appends `s` and a space.
    pub fn word(&mut self, s: &str) -> &mut Line {
        s.bytes().for_each(|b| self.byte(b));
        self.byte(b' ');
        self
    }

    /// Appends `n` in decimal and a space.
    pub fn number(&mut self, n: u32) -> &mut Line {
        let mut digits = [0u8; 10];
        let mut count = 0;
        let mut rest = n;
        for slot in digits.iter_mut() {
            *slot = b'0' + (rest % 10) as u8;
            rest /= 10;
            count += 1;
            if rest == 0 {
                break;
            }
        }
        digits.iter().take(count).rev().for_each(|&d| self.byte(d));
        self.byte(b' ');
        self
    }

    /// Appends the bits of every entry of `values`, in hexadecimal, each followed by a space.
    pub fn bits<T: Bits>(&mut self, values: &[T]) -> &mut Line {
        for v in values {
            let bits = v.bits();
            for k in (0..T::DIGITS).rev() {
                let nibble = (bits >> (4 * k)) & 0xf;
                self.byte(b"0123456789abcdef"[nibble as usize]);
            }
            self.byte(b' ');
        }
        self
    }

    /// The line with its last space replaced by a newline.
    pub fn finish(&mut self) -> &[u8] {
        match self.len.checked_sub(1).and_then(|k| self.bytes.get_mut(k)) {
            Some(last) => *last = b'\n',
            None => self.byte(b'\n'),
        }
        self.bytes.get(..self.len).unwrap_or(&[])
    }
}

impl Default for Line {
    fn default() -> Line {
        Line::new()
    }
}
