//! The page's files, built into the binary: nothing is fetched at run time.

/// The marker in `index.html` that the server replaces with the access token.
pub const TOKEN_MARKER: &str = "{{TOKEN}}";

/// One built-in file: its URL path, content type and text.
#[derive(Clone, Copy, Debug)]
pub struct Asset {
    /// The path the page asks for (`/app.js`).
    pub path: &'static str,
    /// Its `Content-Type`.
    pub content_type: &'static str,
    /// Its content.
    pub body: &'static str,
}

/// The page itself (`/`); [`TOKEN_MARKER`] stands where the token goes.
pub const INDEX: Asset = Asset {
    path: "/",
    content_type: "text/html; charset=utf-8",
    body: include_str!("../assets/index.html"),
};

/// The other files of the page.
pub const FILES: &[Asset] = &[
    Asset {
        path: "/core.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/core.js"),
    },
    Asset {
        path: "/windows.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/windows.js"),
    },
    Asset {
        path: "/menus.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/menus.js"),
    },
    Asset {
        path: "/files.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/files.js"),
    },
    Asset {
        path: "/mainwindow.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/mainwindow.js"),
    },
    Asset {
        path: "/trackball.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/trackball.js"),
    },
    Asset {
        path: "/camera.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/camera.js"),
    },
    Asset {
        path: "/settings.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/settings.js"),
    },
    Asset {
        path: "/editor.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/editor.js"),
    },
    Asset {
        path: "/slices.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/slices.js"),
    },
    Asset {
        path: "/logger.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/logger.js"),
    },
    Asset {
        path: "/console.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/console.js"),
    },
    Asset {
        path: "/app.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/app.js"),
    },
    Asset {
        path: "/help.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../assets/help.js"),
    },
    Asset {
        path: "/style.css",
        content_type: "text/css; charset=utf-8",
        body: include_str!("../assets/style.css"),
    },
];

/// The page with `token` written in.
pub fn index_with_token(token: &str) -> String {
    INDEX.body.replace(TOKEN_MARKER, token)
}
