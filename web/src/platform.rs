//! The browser side: opening a file through a hidden `<input type=file>`, downloads through a
//! Blob and an anchor click, and publishing the app's state to `window.__nurbsEditor` for tests.
//! Natively these do nothing (the native build exists for the headless tests).

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::cell::RefCell;
    use std::rc::Rc;

    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;

    thread_local! {
        static OPENED: Rc<RefCell<Vec<(String, String)>>> = Rc::new(RefCell::new(Vec::new()));
        static LAST_URL: RefCell<Option<String>> = const { RefCell::new(None) };
        static CHANGED: RefCell<Option<String>> = const { RefCell::new(None) };
        static IGNORE: RefCell<Option<String>> = const { RefCell::new(None) };
    }

    /// Shows the browser's file picker; the chosen file arrives through [`take_opened`].
    pub fn open_file_dialog(ctx: &egui::Context) {
        let Some(doc) = web_sys::window().and_then(|w| w.document()) else { return };
        let Ok(el) = doc.create_element("input") else { return };
        let Ok(input) = el.dyn_into::<web_sys::HtmlInputElement>() else { return };
        input.set_type("file");
        input.set_accept(".json,.nsi,.rib,.obj,.usda,.usd,application/json");
        let _ = input.style().set_property("display", "none");
        if let Some(body) = doc.body() {
            let _ = body.append_child(&input);
        }
        let ctx = ctx.clone();
        let inp = input.clone();
        let onchange = Closure::<dyn FnMut()>::new(move || {
            let Some(file) = inp.files().and_then(|f| f.get(0)) else { return };
            let name = file.name();
            let ctx = ctx.clone();
            let promise = file.text();
            wasm_bindgen_futures::spawn_local(async move {
                if let Ok(text) = wasm_bindgen_futures::JsFuture::from(promise).await {
                    if let Some(text) = text.as_string() {
                        OPENED.with(|o| o.borrow_mut().push((name, text)));
                        ctx.request_repaint();
                    }
                }
            });
            inp.remove();
        });
        input.set_onchange(Some(onchange.as_ref().unchecked_ref()));
        onchange.forget();
        input.click();
    }

    /// Reads files dropped on the page; their text arrives through [`take_opened`].
    pub fn read_dropped(ctx: &egui::Context, files: Vec<egui::DroppedFileHandle>) {
        for f in files {
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let name = f.path().display().to_string();
                if let Ok(bytes) = f.bytes_async().await {
                    let text = String::from_utf8_lossy(&bytes).into_owned();
                    OPENED.with(|o| o.borrow_mut().push((name, text)));
                    ctx.request_repaint();
                }
            });
        }
    }

    /// Files opened since the last call: (name, text).
    pub fn take_opened() -> Vec<(String, String)> {
        OPENED.with(|o| std::mem::take(&mut *o.borrow_mut()))
    }

    /// Offers `bytes` as a download named `name`.
    pub fn download(name: &str, mime: &str, bytes: &[u8]) {
        let Some(doc) = web_sys::window().and_then(|w| w.document()) else { return };
        let arr = js_sys::Uint8Array::from(bytes);
        let parts = js_sys::Array::of1(&arr);
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type(mime);
        let Ok(blob) = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts) else {
            return;
        };
        let Ok(url) = web_sys::Url::create_object_url_with_blob(&blob) else { return };
        if let Ok(a) =
            doc.create_element("a").map(|e| e.unchecked_into::<web_sys::HtmlAnchorElement>())
        {
            a.set_href(&url);
            a.set_download(name);
            if let Some(body) = doc.body() {
                let _ = body.append_child(&a);
            }
            a.click();
            a.remove();
        }
        // Revoking at once can cancel the download: revoke the previous one instead.
        if let Some(old) = LAST_URL.with(|u| u.replace(Some(url))) {
            let _ = web_sys::Url::revoke_object_url(&old);
        }
    }

    /// The page's URL fragment without the `#` (empty when there is none).
    pub fn fragment() -> String {
        web_sys::window()
            .and_then(|w| w.location().hash().ok())
            .map(|h| h.trim_start_matches('#').to_owned())
            .unwrap_or_default()
    }

    /// The page's URL with `fragment` as its fragment.
    pub fn link_url(fragment: &str) -> String {
        let Some(loc) = web_sys::window().map(|w| w.location()) else {
            return format!("#{fragment}");
        };
        let base = format!(
            "{}{}{}",
            loc.origin().unwrap_or_default(),
            loc.pathname().unwrap_or_default(),
            loc.search().unwrap_or_default()
        );
        format!("{base}#{fragment}")
    }

    /// Puts `fragment` in the address bar without a new history entry (and without it counting
    /// as a link to open).
    pub fn set_fragment(fragment: &str) {
        IGNORE.with(|i| *i.borrow_mut() = Some(fragment.to_owned()));
        replace_url(&link_url(fragment));
    }

    /// Takes the fragment out of the address bar (no new history entry).
    pub fn clear_fragment() {
        replace_url(link_url("").trim_end_matches('#'));
    }

    fn replace_url(url: &str) {
        if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(url));
        }
    }

    /// Listens for `hashchange` (a link pasted into the address bar of the open editor); the new
    /// fragment arrives through [`take_fragment_change`].
    pub fn watch_fragment(ctx: &egui::Context) {
        let Some(w) = web_sys::window() else { return };
        let ctx = ctx.clone();
        let cb = Closure::<dyn FnMut()>::new(move || {
            let f = fragment();
            let ours = IGNORE.with(|i| i.borrow().as_deref() == Some(f.as_str()));
            if !ours && !f.is_empty() {
                CHANGED.with(|c| *c.borrow_mut() = Some(f));
                ctx.request_repaint();
            }
        });
        let _ = w.add_event_listener_with_callback("hashchange", cb.as_ref().unchecked_ref());
        cb.forget();
    }

    /// A fragment the user navigated to since the last call.
    pub fn take_fragment_change() -> Option<String> {
        CHANGED.with(|c| c.borrow_mut().take())
    }

    fn local_storage() -> Option<web_sys::Storage> {
        web_sys::window().and_then(|w| w.local_storage().ok().flatten())
    }

    /// The stored settings (JSON text), if any.
    pub fn load_settings() -> Option<String> {
        local_storage()?.get_item(super::STORAGE_KEY).ok().flatten()
    }

    /// Stores the settings (JSON text).
    pub fn save_settings(json: &str) {
        if let Some(s) = local_storage() {
            let _ = s.set_item(super::STORAGE_KEY, json);
        }
    }

    /// Writes the app's state (JSON text) to `window.__nurbsEditor`.
    pub fn publish(json: &str) {
        let Some(w) = web_sys::window() else { return };
        if let Ok(v) = js_sys::JSON::parse(json) {
            let _ = js_sys::Reflect::set(&w, &JsValue::from_str("__nurbsEditor"), &v);
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    /// Native: no file picker (the tests load text directly).
    pub fn open_file_dialog(_ctx: &egui::Context) {}
    /// Native: dropped files are read at once.
    pub fn read_dropped(_ctx: &egui::Context, files: Vec<egui::DroppedFileHandle>) {
        for f in files {
            if let Ok(bytes) = f.bytes() {
                let name = f.path().display().to_string();
                OPENED.with(|o| {
                    o.borrow_mut().push((name, String::from_utf8_lossy(&bytes).into_owned()))
                });
            }
        }
    }
    thread_local! {
        static OPENED: std::cell::RefCell<Vec<(String, String)>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    /// Native: files dropped since the last call.
    pub fn take_opened() -> Vec<(String, String)> {
        OPENED.with(|o| std::mem::take(&mut *o.borrow_mut()))
    }
    /// Native: downloads are dropped.
    pub fn download(_name: &str, _mime: &str, _bytes: &[u8]) {}
    /// Native: nothing to publish to.
    pub fn publish(_json: &str) {}
    /// Native: no storage.
    pub fn load_settings() -> Option<String> {
        None
    }
    /// Native: no storage.
    pub fn save_settings(_json: &str) {}
    /// Native: no address bar.
    pub fn fragment() -> String {
        String::new()
    }
    /// Native: the fragment alone.
    pub fn link_url(fragment: &str) -> String {
        format!("#{fragment}")
    }
    /// Native: no address bar.
    pub fn set_fragment(_fragment: &str) {}
    /// Native: no address bar.
    pub fn clear_fragment() {}
    /// Native: no address bar.
    pub fn watch_fragment(_ctx: &egui::Context) {}
    /// Native: no address bar.
    pub fn take_fragment_change() -> Option<String> {
        None
    }
}

pub use imp::*;

/// The local-storage key of the editor's settings (JSON of `app::Settings`).
pub const STORAGE_KEY: &str = "nurbs-patch-editor.settings";
