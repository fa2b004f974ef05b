//! Headless Chromium driven over the DevTools protocol: open a page, evaluate JavaScript in
//! it, and keep every event it sends (console messages, exceptions, network requests).

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use serde_json::{Value, json};
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

/// How long any one answer from the browser may take.
const PATIENCE: Duration = Duration::from_secs(30);

/// The browser to drive: `CAMP_CHROMIUM`, else `chromium` on the PATH.
fn executable() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("CAMP_CHROMIUM") {
        return Some(path.into());
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name)))
        .find(|p| p.is_file())
}

/// The browser process, killed when dropped, even if starting it failed half-way.
struct Process(Child);

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A headless Chromium with one page attached.
pub struct Browser {
    _process: Process,
    socket: WebSocket<MaybeTlsStream<TcpStream>>,
    session: String,
    next_id: u64,
    /// Every event received so far, as `(method, params)`.
    pub events: Vec<(String, Value)>,
    _profile: tempfile::TempDir,
}

impl Browser {
    /// Starts Chromium, or returns `None` when there is none (unless `CAMP_REQUIRE_BROWSER`
    /// is set, as CI sets it, and then a missing browser fails the test).
    pub fn launch() -> Option<Browser> {
        let Some(exe) = executable() else {
            assert!(
                std::env::var_os("CAMP_REQUIRE_BROWSER").is_none(),
                "CAMP_REQUIRE_BROWSER is set but no Chromium was found (set CAMP_CHROMIUM)"
            );
            eprintln!("skipped: no Chromium on this machine (install Debian's chromium)");
            return None;
        };
        let profile = tempfile::tempdir().expect("a temporary profile folder");
        let mut process = Process(
            Command::new(&exe)
                .args([
                    "--headless",
                    "--no-sandbox",
                    "--disable-gpu",
                    "--disable-quic",
                    "--no-first-run",
                    "--disable-background-networking",
                    "--disable-component-update",
                    "--disable-sync",
                    "--remote-debugging-port=0",
                    "--window-size=1280,800",
                ])
                .arg(format!("--user-data-dir={}", profile.path().display()))
                .arg("about:blank")
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap_or_else(|e| panic!("{} does not start: {e}", exe.display())),
        );
        // Chromium prints its DevTools address on stderr; keep draining it after that.
        let stderr = process.0.stderr.take().expect("stderr is piped");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(url) = line.split("DevTools listening on ").nth(1) {
                    let _ = tx.send(url.trim().to_string());
                }
            }
        });
        let url = rx
            .recv_timeout(PATIENCE)
            .expect("Chromium prints its DevTools address");
        let (mut socket, _) = tungstenite::connect(url.as_str()).expect("the DevTools socket");
        if let MaybeTlsStream::Plain(stream) = socket.get_mut() {
            stream
                .set_read_timeout(Some(PATIENCE))
                .expect("a read timeout");
        }
        let mut browser = Browser {
            _process: process,
            socket,
            session: String::new(),
            next_id: 0,
            events: Vec::new(),
            _profile: profile,
        };
        let target = browser.call("Target.createTarget", json!({"url": "about:blank"}));
        let attached = browser.call(
            "Target.attachToTarget",
            json!({"targetId": target["targetId"], "flatten": true}),
        );
        browser.session = attached["sessionId"]
            .as_str()
            .expect("a session id")
            .to_string();
        for domain in ["Runtime", "Log", "Page", "Network"] {
            browser.call(&format!("{domain}.enable"), json!({}));
        }
        Some(browser)
    }

    /// Sends a command (to the page once one is attached) and waits for its result.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({"id": id, "method": method, "params": params});
        if !self.session.is_empty() {
            message["sessionId"] = json!(self.session);
        }
        self.socket
            .send(Message::text(message.to_string()))
            .expect("the browser takes commands");
        loop {
            let reply = self.receive();
            if reply["id"] == json!(id) {
                assert!(reply.get("error").is_none(), "{method}: {reply}");
                return reply["result"].clone();
            }
        }
    }

    /// The next message; events are kept.
    fn receive(&mut self) -> Value {
        loop {
            let message = self.socket.read().expect("the browser answers in time");
            let Message::Text(text) = message else {
                continue;
            };
            let value: Value = serde_json::from_str(&text).expect("DevTools speaks JSON");
            if let Some(method) = value["method"].as_str() {
                self.events
                    .push((method.to_string(), value["params"].clone()));
            }
            return value;
        }
    }

    /// Loads `url` and waits for its load event.
    pub fn open(&mut self, url: &str) {
        self.call("Page.navigate", json!({"url": url}));
        while !self
            .events
            .iter()
            .any(|(method, _)| method == "Page.loadEventFired")
        {
            self.receive();
        }
    }

    /// Evaluates `expression` in the page and returns its value (JSON-serialisable).
    pub fn eval(&mut self, expression: &str) -> Value {
        let result = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true, "awaitPromise": true}),
        );
        assert!(
            result.get("exceptionDetails").is_none(),
            "{expression}: {result}"
        );
        result["result"]["value"].clone()
    }

    /// What the page reported as errors: uncaught exceptions, console errors and warnings,
    /// and the browser's log errors.
    pub fn errors(&self) -> Vec<String> {
        self.events
            .iter()
            .filter(|(method, params)| match method.as_str() {
                "Runtime.exceptionThrown" => true,
                "Runtime.consoleAPICalled" => {
                    matches!(
                        params["type"].as_str(),
                        Some("error" | "assert" | "warning")
                    )
                }
                "Log.entryAdded" => params["entry"]["level"] == "error",
                _ => false,
            })
            .map(|(method, params)| format!("{method}: {params}"))
            .collect()
    }

    /// Every URL the page requested.
    pub fn requests(&self) -> Vec<String> {
        self.events
            .iter()
            .filter(|(method, _)| method == "Network.requestWillBeSent")
            .filter_map(|(_, params)| params["request"]["url"].as_str().map(String::from))
            .collect()
    }
}
