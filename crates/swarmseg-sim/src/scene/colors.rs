//! Group colours (`[groups] colors`, and groups named after a colour): what the viewer and the
//! plots draw each group in. A colour is a name from [`NAMED`] or `#rrggbb`.

use super::SceneError;

/// The colour names a scene may use, with what they are drawn as (the CSS colours of those
/// names, darkened where the CSS one is too pale on a white plot or a dark viewer).
pub const NAMED: [(&str, [u8; 3]); 20] = [
    ("red", [220, 40, 40]),
    ("green", [40, 170, 70]),
    ("blue", [40, 100, 220]),
    ("yellow", [235, 200, 20]),
    ("orange", [245, 140, 30]),
    ("purple", [140, 60, 180]),
    ("cyan", [30, 200, 210]),
    ("magenta", [220, 40, 200]),
    ("pink", [245, 130, 170]),
    ("brown", [140, 90, 40]),
    ("black", [30, 30, 30]),
    ("white", [235, 235, 235]),
    ("gray", [128, 128, 128]),
    ("grey", [128, 128, 128]),
    ("lime", [150, 220, 0]),
    ("teal", [0, 128, 128]),
    ("navy", [0, 0, 128]),
    ("maroon", [128, 0, 0]),
    ("olive", [128, 128, 0]),
    ("violet", [150, 90, 230]),
];

/// `text` as a colour: a name of [`NAMED`] (any case) or `#rrggbb`.
pub fn parse(text: &str) -> Option<[u8; 3]> {
    let t = text.trim();
    if let Some(hex) = t.strip_prefix('#') {
        if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return None;
        }
        let byte = |k: usize| u8::from_str_radix(&hex[k..k + 2], 16).ok();
        return Some([byte(0)?, byte(2)?, byte(4)?]);
    }
    NAMED
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(t))
        .map(|(_, rgb)| *rgb)
}

/// `[groups] colors`, one per group.
pub(super) fn resolve(colors: &[String], groups: usize) -> Result<Vec<[u8; 3]>, SceneError> {
    if colors.len() != groups {
        return Err(SceneError::at(
            "groups.colors",
            format!("has {} colours for {groups} groups", colors.len()),
        ));
    }
    colors
        .iter()
        .enumerate()
        .map(|(k, c)| {
            parse(c).ok_or_else(|| {
                SceneError::at(
                    format!("groups.colors[{k}]"),
                    format!(
                        "{c:?} is not a colour: use \"#rrggbb\" or one of {}",
                        NAMED.map(|(n, _)| n).join(", ")
                    ),
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_hex() {
        assert_eq!(parse("orange"), Some([245, 140, 30]));
        assert_eq!(parse("Orange"), Some([245, 140, 30]));
        assert_eq!(parse("#ff8000"), Some([255, 128, 0]));
        assert_eq!(parse("#ff80"), None);
        assert_eq!(parse("#gg8000"), None);
        assert_eq!(parse("group-0"), None);
    }
}
