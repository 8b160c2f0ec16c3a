//! The plan viewer: a local web page that shows a hexapose plan in 3D, served with the real
//! planner behind it.
//!
//! [`Viewer::start`] binds a blocking HTTP server (`tiny_http`) and answers:
//!
//! | route | answer |
//! |---|---|
//! | `GET /` | the page (`viewer-assets/index.html`) |
//! | `GET /assets/...` | its script, style sheet and the vendored three.js, all compiled in |
//! | `GET /api/presets` | every preset robot with its default request |
//! | `POST /api/plan` | the plan for a JSON request ([`api::ViewRequest`]), or a refusal |
//!
//! A refusal is a 400 whose body is `{"error": {"kind", "message", ...}}`: the message is
//! hexapose's error as it displays, with the leg, joint, reason and path point where the error
//! has them ([`api::planner_error_json`]). Bodies over [`MAX_BODY_BYTES`], malformed JSON,
//! unknown fields and out-of-range values are 400s too. Planning time is bounded by the
//! planner's own sample counts (the defaults of [`hexapose::PlannerConfig::new`], which a
//! request cannot change) and the reply by [`api::MAX_SAMPLES`].
//!
//! The server binds to loopback unless told another address, and never panics on a request:
//! [`handle`] is a plain function of the method, path and body, and a panic inside it would
//! still be caught and answered with a 500.

pub mod api;
mod assets;

use std::io::Read;
use std::net::SocketAddr;
use std::sync::Arc;
use std::thread::JoinHandle;

use serde_json::json;

pub use assets::THREE_VERSION;

/// The largest request body accepted (bytes): 256 KiB, room for a robot file of many legs.
pub const MAX_BODY_BYTES: usize = 256 * 1024;

/// The most bytes of an oversized body read and thrown away before the refusal is sent, so the
/// client sees the 400 rather than a reset connection.
const MAX_DRAIN_BYTES: u64 = 16 * 1024 * 1024;

/// An HTTP answer: status, content type and body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// The status code.
    pub status: u16,
    /// The `Content-Type`.
    pub content_type: &'static str,
    /// The body.
    pub body: Vec<u8>,
}

impl Reply {
    fn json(status: u16, value: &serde_json::Value) -> Reply {
        Reply {
            status,
            content_type: "application/json; charset=utf-8",
            body: value.to_string().into_bytes(),
        }
    }

    fn bad_request(message: impl Into<String>) -> Reply {
        let b = api::BadRequest {
            message: message.into(),
            field: None,
        };
        Reply::json(400, &b.to_json())
    }

    /// The body as text (lossy), for tests and logs.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// What a request's body turned out to be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Body {
    /// All of it (at most [`MAX_BODY_BYTES`]).
    Complete(Vec<u8>),
    /// More than [`MAX_BODY_BYTES`]: refused unread.
    TooLarge,
    /// It could not be read.
    Unreadable(String),
}

/// Answers one request: `method` (`GET`, `POST`), the `url` path with any query, its body.
pub fn handle(method: &str, url: &str, body: Body) -> Reply {
    let path = url.split(['?', '#']).next().unwrap_or("");
    match (method, path) {
        ("POST", "/api/plan") => plan_reply(body),
        (_, "/api/plan") => Reply::json(
            405,
            &json!({ "error": { "kind": "method", "message": "POST a JSON plan request to /api/plan" } }),
        ),
        ("GET" | "HEAD", "/api/presets") => Reply::json(200, &api::presets_json()),
        ("GET" | "HEAD", _) => match assets::find(path) {
            Some((content_type, bytes)) => Reply {
                status: 200,
                content_type,
                body: bytes.to_vec(),
            },
            None => Reply::json(
                404,
                &json!({ "error": { "kind": "not_found", "message": format!("no page at {path}") } }),
            ),
        },
        _ => Reply::json(
            405,
            &json!({ "error": { "kind": "method", "message": format!("{method} is not served at {path}") } }),
        ),
    }
}

fn plan_reply(body: Body) -> Reply {
    let bytes = match body {
        Body::Complete(b) => b,
        Body::TooLarge => {
            return Reply::bad_request(format!(
                "the request body is larger than {} KiB: send a robot description and request \
                 of at most that size",
                MAX_BODY_BYTES / 1024
            ))
        }
        Body::Unreadable(e) => return Reply::bad_request(format!("cannot read the request: {e}")),
    };
    let Ok(text) = std::str::from_utf8(&bytes) else {
        return Reply::bad_request("the request body is not UTF-8 text");
    };
    let request = match api::parse_request(text) {
        Ok(r) => r,
        Err(b) => return Reply::json(400, &b.to_json()),
    };
    match api::plan_json(&request) {
        Ok(v) => Reply::json(200, &v),
        Err(refusal) => Reply::json(400, &refusal.to_json()),
    }
}

/// Reads at most [`MAX_BODY_BYTES`] of a body; a longer one is drained (up to a bound) and
/// reported as [`Body::TooLarge`].
pub fn read_body(reader: &mut dyn Read, declared: Option<usize>) -> Body {
    if declared.is_some_and(|n| n > MAX_BODY_BYTES) {
        let _ = std::io::copy(&mut reader.take(MAX_DRAIN_BYTES), &mut std::io::sink());
        return Body::TooLarge;
    }
    let mut buf = Vec::new();
    match reader.take(MAX_BODY_BYTES as u64 + 1).read_to_end(&mut buf) {
        Ok(_) if buf.len() > MAX_BODY_BYTES => {
            let _ = std::io::copy(&mut reader.take(MAX_DRAIN_BYTES), &mut std::io::sink());
            Body::TooLarge
        }
        Ok(_) => Body::Complete(buf),
        Err(e) => Body::Unreadable(e.to_string()),
    }
}

fn respond(mut request: tiny_http::Request) {
    let method = request.method().as_str().to_string();
    let url = request.url().to_string();
    let body = if method == "POST" {
        let declared = request.body_length();
        read_body(request.as_reader(), declared)
    } else {
        Body::Complete(Vec::new())
    };
    let reply = std::panic::catch_unwind(|| handle(&method, &url, body)).unwrap_or_else(|_| {
        Reply::json(
            500,
            &json!({ "error": { "kind": "internal", "message": "the viewer failed on this request" } }),
        )
    });
    // Always a Content-Length, never chunked (tiny_http chunks bodies over 32 KiB by default).
    let mut response = tiny_http::Response::from_data(reply.body)
        .with_status_code(reply.status)
        .with_chunked_threshold(usize::MAX);
    for (name, value) in [
        ("Content-Type", reply.content_type),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
    ] {
        if let Ok(h) = tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            response.add_header(h);
        }
    }
    // A client that went away gets no answer; nothing else to do.
    let _ = request.respond(response);
}

/// A running viewer: the server and the thread answering it. Dropping it stops the server.
pub struct Viewer {
    server: Arc<tiny_http::Server>,
    addr: SocketAddr,
    thread: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for Viewer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Viewer").field("addr", &self.addr).finish()
    }
}

impl Viewer {
    /// Binds `addr` (`127.0.0.1:0` for a free loopback port) and answers requests on a thread of
    /// its own until dropped or [`Viewer::stop`]ped.
    ///
    /// # Errors
    /// The bind's error, in words.
    pub fn start(addr: &str) -> Result<Viewer, String> {
        let server =
            tiny_http::Server::http(addr).map_err(|e| format!("cannot listen on {addr}: {e}"))?;
        let addr = server
            .server_addr()
            .to_ip()
            .ok_or_else(|| format!("{addr} is not an IP address"))?;
        let server = Arc::new(server);
        let worker = Arc::clone(&server);
        let thread = std::thread::Builder::new()
            .name("viewer".into())
            .spawn(move || {
                // `recv` fails only once the server is unblocked (stopped).
                while let Ok(request) = worker.recv() {
                    respond(request);
                }
            })
            .map_err(|e| format!("cannot start the server thread: {e}"))?;
        Ok(Viewer {
            server,
            addr,
            thread: Some(thread),
        })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's address, `http://127.0.0.1:PORT/`.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Waits until the server stops (it does not stop by itself).
    pub fn wait(mut self) {
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// Stops the server and waits for its thread.
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        self.server.unblock();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        self.shutdown();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_and_its_assets_are_served() {
        let page = handle("GET", "/", Body::Complete(vec![]));
        assert_eq!(page.status, 200);
        assert!(page.content_type.starts_with("text/html"));
        assert!(page.text().contains("id=\"period\""));
        for path in [
            "/assets/viewer.js",
            "/assets/viewer.css",
            "/assets/vendor/three/three.module.min.js",
            "/assets/vendor/three/three.core.min.js",
            "/assets/vendor/three/OrbitControls.js",
        ] {
            let r = handle("GET", path, Body::Complete(vec![]));
            assert_eq!(r.status, 200, "{path}");
            assert!(!r.body.is_empty(), "{path}");
        }
        assert_eq!(
            handle("GET", "/nothing", Body::Complete(vec![])).status,
            404
        );
        assert_eq!(
            handle("GET", "/api/plan", Body::Complete(vec![])).status,
            405
        );
    }

    #[test]
    fn an_oversized_body_is_refused() {
        let big = vec![b' '; MAX_BODY_BYTES + 10];
        assert_eq!(read_body(&mut big.as_slice(), None), Body::TooLarge);
        assert_eq!(
            read_body(&mut big.as_slice(), Some(big.len())),
            Body::TooLarge
        );
        let ok = vec![b' '; MAX_BODY_BYTES];
        assert_eq!(
            read_body(&mut ok.as_slice(), None),
            Body::Complete(ok.clone())
        );
        let r = handle("POST", "/api/plan", Body::TooLarge);
        assert_eq!(r.status, 400);
        assert!(r.text().contains("larger than 256 KiB"), "{}", r.text());
    }

    #[test]
    fn garbage_is_a_400_not_a_panic() {
        for body in [
            &b""[..],
            b"{",
            b"null",
            b"[]",
            b"{\"robot\":{\"preset\":\"paper_prototype\"}}",
            b"\xff\xfe",
            b"{\"robot\":{\"file\":{\"legs\":[1,2,3,4]}},\"stance\":{\"joints_deg\":[]},\"grounded\":[],\"from_deg\":[0,0,0],\"to_deg\":[0,0,0],\"method\":\"smooth\",\"period\":\"natural\"}",
        ] {
            let r = handle("POST", "/api/plan", Body::Complete(body.to_vec()));
            assert_eq!(r.status, 400, "{}", String::from_utf8_lossy(body));
            let v: serde_json::Value = serde_json::from_slice(&r.body).expect("a JSON refusal");
            assert!(v["error"]["message"].as_str().is_some_and(|m| !m.is_empty()));
        }
    }
}
