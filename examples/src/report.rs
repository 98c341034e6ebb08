//! The closing block every example prints: one `name: value` line per result.

use std::fmt::Display;

/// Collects `name: value` lines and prints them as the example's final block.
#[derive(Debug, Default)]
pub struct Report {
    lines: Vec<(String, String)>,
}

impl Report {
    /// An empty report.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a line. `name` is a snake_case key (lower-case letters, digits and `_`, see
    /// [`is_snake_case`]), so
    /// that scripts can read the block; debug builds (and so the tests) check it.
    pub fn line(&mut self, name: &str, value: impl Display) -> &mut Self {
        debug_assert!(is_snake_case(name), "report key {name:?} is not snake_case");
        self.lines.push((name.to_string(), value.to_string()));
        self
    }

    /// Adds a floating-point line with `digits` significant digits.
    pub fn num(&mut self, name: &str, value: f64, digits: usize) -> &mut Self {
        self.line(name, format_sig(value, digits))
    }

    /// The lines, in the order they were added.
    #[must_use]
    pub fn lines(&self) -> &[(String, String)] {
        &self.lines
    }

    /// The value of the first line called `name`, if any.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&str> {
        self.lines
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// The lines as text.
    #[must_use]
    pub fn render(&self) -> String {
        self.lines
            .iter()
            .map(|(n, v)| format!("{n}: {v}\n"))
            .collect()
    }

    /// Prints the block to standard output.
    pub fn print(&self) {
        print!("{}", self.render());
    }
}

/// True for a snake_case key: lower-case ASCII letters, digits and single `_` between
/// words, starting with a letter; a `.` may join such keys (`scene.key`, the tour's).
#[must_use]
pub fn is_snake_case(name: &str) -> bool {
    name.split('.').all(is_snake_word)
}

/// `text` as a snake_case key: lower-case, every run of other characters one `_`
/// ("box counting (all scales)" → "box_counting_all_scales").
#[must_use]
pub fn snake_key(text: &str) -> String {
    let mut key = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            key.push(c.to_ascii_lowercase());
        } else if !key.is_empty() && !key.ends_with('_') {
            key.push('_');
        }
    }
    while key.ends_with('_') {
        key.pop();
    }
    key
}

fn is_snake_word(name: &str) -> bool {
    name.starts_with(|c: char| c.is_ascii_lowercase())
        && !name.ends_with('_')
        && !name.contains("__")
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// `value` with `digits` significant digits, in plain or scientific notation as fits.
#[must_use]
pub fn format_sig(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let mag = value.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.prec$e}", prec = digits.saturating_sub(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(format_sig(1234.5678, 3), "1235");
        assert_eq!(format_sig(0.012345, 3), "0.0123");
        assert_eq!(format_sig(1.5e-7, 2), "1.5e-7");
        let mut r = Report::new();
        r.line("particles", 10).num("time", 0.5, 3);
        assert_eq!(r.render(), "particles: 10\ntime: 0.500\n");
        assert_eq!(r.get("time"), Some("0.500"));
        assert_eq!(r.get("pressure"), None);
        assert_eq!(r.lines().len(), 2);
    }

    #[test]
    fn text_becomes_a_snake_key() {
        assert_eq!(
            snake_key("box counting (all scales)"),
            "box_counting_all_scales"
        );
        assert_eq!(snake_key("Radius of gyration"), "radius_of_gyration");
        assert!(is_snake_case(&snake_key("density profile")));
    }

    #[test]
    fn keys_are_snake_case() {
        for good in [
            "particles",
            "t_end",
            "d_2d",
            "energy_change_j",
            "pile.angle_deg",
        ] {
            assert!(is_snake_case(good), "{good}");
        }
        for bad in [
            "Gamma",
            "wall seconds",
            "decay/length",
            "_x",
            "x_",
            "a__b",
            "2d",
            "",
        ] {
            assert!(!is_snake_case(bad), "{bad}");
        }
    }
}
