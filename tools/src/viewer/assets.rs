//! The page's files, compiled into the binary so the viewer runs offline from one executable.

/// The version of three.js vendored in `viewer-assets/vendor/three/`.
pub const THREE_VERSION: &str = "0.172.0";

/// Every file served, by path: the content type and the bytes.
const FILES: [(&str, &str, &[u8]); 9] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_bytes!("../../viewer-assets/index.html"),
    ),
    (
        "/index.html",
        "text/html; charset=utf-8",
        include_bytes!("../../viewer-assets/index.html"),
    ),
    (
        "/assets/viewer.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../viewer-assets/viewer.js"),
    ),
    (
        "/assets/plots.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../viewer-assets/plots.js"),
    ),
    (
        "/assets/viewer.css",
        "text/css; charset=utf-8",
        include_bytes!("../../viewer-assets/viewer.css"),
    ),
    (
        "/assets/vendor/three/three.module.min.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../viewer-assets/vendor/three/three.module.min.js"),
    ),
    (
        "/assets/vendor/three/three.core.min.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../viewer-assets/vendor/three/three.core.min.js"),
    ),
    (
        "/assets/vendor/three/OrbitControls.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../viewer-assets/vendor/three/OrbitControls.js"),
    ),
    (
        "/assets/vendor/three/LICENSE",
        "text/plain; charset=utf-8",
        include_bytes!("../../viewer-assets/vendor/three/LICENSE"),
    ),
];

/// The file at `path`, if one is served there.
pub(super) fn find(path: &str) -> Option<(&'static str, &'static [u8])> {
    FILES
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|(_, t, b)| (*t, *b))
}
