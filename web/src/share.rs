//! Shareable links: the document and the view settings in the URL fragment,
//! `#s=<base64url(deflate(JSON))>` (raw deflate, RFC 1951, by `miniz_oxide`; base64url without
//! padding, RFC 4648 §5).
//!
//! The JSON is a [`Link`]: a format version, the patches as attribute-form JSON values (one for
//! a lone patch; every patch of an open scene, with the scene's file name and whether the model
//! view is on) with the active one, and the persisted [`Settings`] (tolerance, smallest angle,
//! 3D layers, camera, analysis shading, ...).
//! Numbers are written with shortest round-trip formatting, so a link restores the document
//! exactly. Links longer than [`MAX_LINK_CHARS`] are refused with a message saying to save the
//! JSON instead.

use serde::{Deserialize, Serialize};

use crate::app::Settings;

/// The prefix of a link's fragment (after `#`).
pub const PREFIX: &str = "s=";

/// The longest link fragment made (characters after `#`): 16 000. Browsers take far more
/// (Chromium 2 MB, Firefox and Safari well over 64 KB) but mail clients, chats and issue
/// trackers are where links travel, and some cut or refuse links of a few tens of KB; 16 000
/// characters hold about 12 KB of deflated JSON, e.g. a 30 x 30 patch with a few trim loops.
pub const MAX_LINK_CHARS: usize = 16_000;

/// The largest inflated link accepted (a link is never trusted to be small).
pub const MAX_INFLATED_BYTES: usize = 8 << 20;

/// The link's format version.
pub const VERSION: u32 = 1;

/// One patch of a link: its name and its attribute form as a JSON object.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct LinkPatch {
    /// The patch's name (a file name, or the patch's name in a scene).
    pub name: String,
    /// The attribute form (`nu`, `nv`, ..., `trimcurves.*`).
    pub doc: serde_json::Value,
}

/// What a link holds.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Link {
    /// Format version ([`VERSION`]).
    pub v: u32,
    /// The patches: one, or every patch of the open scene (in its order).
    pub patches: Vec<LinkPatch>,
    /// Index of the patch being edited.
    pub active: usize,
    /// The view settings (`patch_json` empty: the document is in `patches`).
    pub settings: Settings,
    /// The open scene's file name (its format by the extension); empty for a lone patch.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub scene: String,
    /// Whether the model view is on (a scene's link).
    #[serde(default)]
    pub model_view: bool,
}

/// Why a link could not be made or read.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkError {
    /// The link would be longer than [`MAX_LINK_CHARS`].
    TooLarge {
        /// Its length in characters.
        chars: usize,
    },
    /// The fragment is not a link of this editor, or is damaged.
    Damaged(String),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkError::TooLarge { chars } => write!(
                f,
                "the document is too large for a link ({chars} characters compressed; the limit is {MAX_LINK_CHARS}): save the JSON and share the file instead"
            ),
            LinkError::Damaged(why) => write!(f, "the link is damaged or incomplete: {why}"),
        }
    }
}

impl Link {
    /// A link of one patch (`json`: its attribute form as text) with `settings`.
    ///
    /// # Errors
    /// [`LinkError::Damaged`] when `json` is not a JSON object.
    pub fn single(name: &str, json: &str, settings: &Settings) -> Result<Link, LinkError> {
        let doc: serde_json::Value =
            serde_json::from_str(json).map_err(|e| LinkError::Damaged(e.to_string()))?;
        if !doc.is_object() {
            return Err(LinkError::Damaged("the document is not a JSON object".into()));
        }
        Ok(Link::new(vec![LinkPatch { name: name.into(), doc }], 0, settings))
    }

    /// A link of `patches` (patch `active` edited) with `settings`, a lone patch's until
    /// [`Link::scene`] is set.
    #[must_use]
    pub fn new(patches: Vec<LinkPatch>, active: usize, settings: &Settings) -> Link {
        let settings = Settings { patch_json: String::new(), ..settings.clone() };
        Link { v: VERSION, patches, active, settings, scene: String::new(), model_view: false }
    }

    /// The fragment (without `#`): `s=` and the compressed, encoded JSON.
    ///
    /// # Errors
    /// [`LinkError::TooLarge`] beyond [`MAX_LINK_CHARS`].
    pub fn to_fragment(&self) -> Result<String, LinkError> {
        let json = serde_json::to_vec(self).map_err(|e| LinkError::Damaged(e.to_string()))?;
        let packed = miniz_oxide::deflate::compress_to_vec(&json, 9);
        let out = format!("{PREFIX}{}", base64url_encode(&packed));
        if out.len() > MAX_LINK_CHARS {
            return Err(LinkError::TooLarge { chars: out.len() });
        }
        Ok(out)
    }

    /// Reads a fragment (with or without the leading `#`). `Ok(None)` when it is not a link of
    /// this editor (an empty or unrelated fragment).
    ///
    /// # Errors
    /// [`LinkError::Damaged`] when it is one but cannot be read: bad base64url, bad deflate
    /// data, inflating beyond [`MAX_INFLATED_BYTES`], not a link's JSON, a newer version, no
    /// patches or the active index out of range.
    pub fn from_fragment(fragment: &str) -> Result<Option<Link>, LinkError> {
        let f = fragment.strip_prefix('#').unwrap_or(fragment);
        let Some(data) = f.strip_prefix(PREFIX) else { return Ok(None) };
        if data.len() > MAX_LINK_CHARS {
            return Err(LinkError::Damaged(format!("longer than {MAX_LINK_CHARS} characters")));
        }
        let bad = |why: String| LinkError::Damaged(why);
        let packed = base64url_decode(data).ok_or_else(|| bad("not base64url".into()))?;
        let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_INFLATED_BYTES)
            .map_err(|e| bad(format!("not deflate data ({:?})", e.status)))?;
        let link: Link =
            serde_json::from_slice(&json).map_err(|e| bad(format!("not a link: {e}")))?;
        if link.v > VERSION {
            return Err(bad(format!(
                "made by a newer editor (format {}, this one reads {VERSION})",
                link.v
            )));
        }
        if link.active >= link.patches.len() {
            return Err(bad(format!(
                "active patch {} of {} patches",
                link.active,
                link.patches.len()
            )));
        }
        Ok(Some(link))
    }

    /// The active patch's name and attribute form as JSON text.
    #[must_use]
    pub fn active_patch(&self) -> (&str, String) {
        let p = &self.patches[self.active.min(self.patches.len().saturating_sub(1))];
        (&p.name, p.doc.to_string())
    }
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// base64url without padding (RFC 4648 §5).
#[must_use]
pub fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..=c.len() {
            out.push(char::from(ALPHABET[(n >> (18 - 6 * k)) as usize & 63]));
        }
    }
    out
}

/// Decodes base64url without padding (trailing `=` tolerated); `None` on any other character
/// or an impossible length.
#[must_use]
pub fn base64url_decode(text: &str) -> Option<Vec<u8>> {
    let t = text.trim_end_matches('=').as_bytes();
    if t.len() % 4 == 1 {
        return None;
    }
    let val = |b: u8| ALPHABET.iter().position(|&a| a == b).map(|p| p as u32);
    let mut out = Vec::with_capacity(t.len() * 3 / 4);
    for c in t.chunks(4) {
        let mut n = 0u32;
        for (k, &b) in c.iter().enumerate() {
            n |= val(b)? << (18 - 6 * k);
        }
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..c.len()]);
    }
    Some(out)
}
