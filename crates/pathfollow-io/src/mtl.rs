//! Wavefront material libraries (`.mtl`): the diffuse colour `Kd` of each `newmtl`, which
//! is what pathfollow draws of a material (its `usemtl` faces in that colour).
//!
//! `Kd r g b` (one number means grey) is taken as linear RGB in `0..=1`, as Blender writes
//! and reads it; `Kd spectral ...` and `Kd xyz ...`, textures and every other statement are
//! skipped. A library is never an error for the model that names it: what cannot be read in
//! it is a note, and the material is drawn without its colour.

use glam::Vec4;

/// The materials of one library: each name with its diffuse colour (`None` without `Kd`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Library {
    /// `(name, Kd)` in the order of their `newmtl` lines.
    pub materials: Vec<(String, Option<Vec4>)>,
    /// What could not be read (`FILE:LINE: note: ...`).
    pub notes: Vec<String>,
}

impl Library {
    /// Parses the text of a library; `file` names it in notes.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_io::mtl::Library;
    ///
    /// let lib = Library::parse("newmtl red\nKd 0.8 0.1 0.1\nnewmtl grey\nKd 0.5\n", "a.mtl");
    /// assert_eq!(lib.color("red"), Some(glam::Vec4::new(0.8, 0.1, 0.1, 1.0)));
    /// assert_eq!(lib.color("grey"), Some(glam::Vec4::new(0.5, 0.5, 0.5, 1.0)));
    /// assert!(lib.notes.is_empty());
    /// ```
    #[must_use]
    pub fn parse(text: &str, file: &str) -> Library {
        let mut lib = Library::default();
        for (i, raw) in text.lines().enumerate() {
            let content = raw.find('#').map_or(raw, |k| &raw[..k]).trim();
            let (keyword, rest) = content
                .split_once(char::is_whitespace)
                .unwrap_or((content, ""));
            let note = |what: String| format!("{file}:{}: note: {what}", i + 1);
            match keyword {
                "newmtl" => lib.materials.push((rest.trim().to_owned(), None)),
                "Kd" => {
                    let words: Vec<&str> = rest.split_whitespace().collect();
                    if matches!(words.first(), Some(&"spectral" | &"xyz")) {
                        continue;
                    }
                    let numbers: Option<Vec<f32>> = words
                        .iter()
                        .map(|w| w.parse::<f32>().ok().filter(|x| x.is_finite()))
                        .collect();
                    let rgb = match numbers.as_deref() {
                        Some(&[g]) => Some([g; 3]),
                        Some(&[r, g, b]) => Some([r, g, b]),
                        _ => None,
                    };
                    match (rgb, lib.materials.last_mut()) {
                        (Some([r, g, b]), Some((_, kd))) => {
                            *kd = Some(Vec4::new(r, g, b, 1.0).clamp(Vec4::ZERO, Vec4::ONE));
                        }
                        (Some(_), None) => lib.notes.push(note(
                            "Kd before any newmtl; it belongs to no material".to_owned(),
                        )),
                        (None, _) => lib.notes.push(note(format!(
                            "expected Kd r g b (numbers from 0 to 1), found \"{content}\"; the material is drawn without its colour"
                        ))),
                    }
                }
                _ => {}
            }
        }
        lib
    }

    /// The diffuse colour of material `name` (the last definition of that name wins).
    #[must_use]
    pub fn color(&self, name: &str) -> Option<Vec4> {
        self.materials
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .and_then(|(_, kd)| *kd)
    }

    /// Whether the library defines material `name`.
    #[must_use]
    pub fn defines(&self, name: &str) -> bool {
        self.materials.iter().any(|(n, _)| n == name)
    }
}
