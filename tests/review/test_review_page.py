#!/usr/bin/python3
"""The review page in real headless Chromium (Debian's chromium, driven over the DevTools
protocol with python3-websocket): the page renders its sample images (checked in a
screenshot), a decision made with the page's keyboard controls is in the store after a
restart (freehoi query review=accepted, the page, and h5py on the review shard), and the server
refuses requests without its token and paths it does not serve.

usage: test_review_page.py FREEHOI_BIN WORK_DIR
"""
import base64
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

import h5py
import matplotlib.image
import numpy as np
import websocket

freehoi, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
subprocess.run([freehoi, "demo", "--out", f"{work}/demo", "--no-progress"], check=True,
               stdout=subprocess.DEVNULL)
store = f"{work}/demo-hoi"


def start_server():
    p = subprocess.Popen([freehoi, "review", store], stdout=subprocess.PIPE, text=True)
    for _ in range(3):
        line = p.stdout.readline()
        if "http://" in line:
            return p, line.strip()
    raise SystemExit("freehoi review printed no URL")


def stop_server(p):
    p.send_signal(signal.SIGINT)
    assert p.wait(timeout=20) == 0, "freehoi review did not stop cleanly on SIGINT"


def http(url, data=None, headers=None):
    req = urllib.request.Request(url, data=data, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


server, url = start_server()
base, token = url.split("/?token=")
assert base.startswith("http://127.0.0.1:"), f"binds to localhost by default: {url}"
assert len(token) == 32, token

# The token guards everything; a decision also needs it in a header a foreign page cannot set.
assert http(base + "/")[0] == 403
assert http(base + "/?token=wrong")[0] == 403
assert http(base + "/api/samples")[0] == 403
status, body = http(base + "/api/decide?token=" + token, data=b'{"id": "1", "verdict": "accepted"}')
assert status == 403, (status, body)
assert http(base + "/../../etc/passwd?token=" + token)[0] in (400, 404)
assert http(base + "/api/render/..%2F..%2Fetc%2Fpasswd?token=" + token)[0] == 404
status, body = http(base + "/api/samples?token=" + token + "&where=nosuchkey%3D1")
assert status == 400 and b"unknown key" in body, body
samples = json.loads(http(base + "/api/samples?token=" + token)[1])
assert len(samples) > 3, samples

# Chromium, headless, on a DevTools port it picks itself.
profile = tempfile.mkdtemp(prefix="freehoi-chromium-")
chrome = subprocess.Popen(
    ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
     "--remote-debugging-port=0", f"--user-data-dir={profile}", "--window-size=1280,1000",
     "about:blank"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
try:
    port_file = os.path.join(profile, "DevToolsActivePort")
    for _ in range(300):
        if os.path.exists(port_file) and open(port_file).read().count("\n") >= 1:
            break
        time.sleep(0.1)
    devtools_port = int(open(port_file).read().split()[0])
    targets = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{devtools_port}/json/list").read())
    page = next(t for t in targets if t["type"] == "page")
    ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=60)
    next_id = [0]

    def cdp(method, **params):
        next_id[0] += 1
        ws.send(json.dumps({"id": next_id[0], "method": method, "params": params}))
        while True:
            msg = json.loads(ws.recv())
            if msg.get("id") == next_id[0]:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg["result"]

    def js(expr):
        r = cdp("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        return r["result"].get("value")

    def wait_for(expr, what, seconds=60):
        for _ in range(seconds * 10):
            if js(expr):
                return
            time.sleep(0.1)
        raise SystemExit(f"timed out waiting for {what}: {js('document.body.innerText')[:500]}")

    def key(k, code=None, text=None):
        common = {"key": k, "code": code or k}
        if text:
            common["text"] = text
        cdp("Input.dispatchKeyEvent", type="keyDown", **common)
        cdp("Input.dispatchKeyEvent", type="keyUp", **common)

    cdp("Page.enable")
    cdp("Page.navigate", url=url)
    wait_for("document.body && document.body.dataset.ready === '1'", "the grid")
    cards = js("document.querySelectorAll('.card').length")
    assert cards == len(samples), (cards, len(samples))
    wait_for("[...document.querySelectorAll('.card img')].every(i => i.dataset.loaded)",
             "the renders")
    loaded = js("[...document.querySelectorAll('.card img')].filter(i => i.dataset.loaded === '1'"
                " && i.naturalWidth > 100).length")
    assert loaded == cards, f"{loaded} of {cards} renders shown"

    # The screenshot shows the renders: hand skin and red contacts, not an empty page.
    shot = base64.b64decode(cdp("Page.captureScreenshot", format="png")["data"])
    open(os.path.join(work, "review-grid.png"), "wb").write(shot)
    img = matplotlib.image.imread(io.BytesIO(shot), format="png")[..., :3]
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    red = np.count_nonzero((r > 0.7) & (g < 0.3) & (b < 0.3))
    skin = np.count_nonzero((r > 0.75) & (g > 0.55) & (g < 0.85) & (b > 0.4) & (b < 0.75) & (r - b > 0.12))
    assert red > 200 and skin > 2000, f"screenshot: {red} red, {skin} skin-coloured pixels"

    # Keyboard: move right, accept; open it, write a note, Enter saves it.
    key("ArrowRight")
    chosen = js("samples[sel].id")
    assert chosen == samples[1]["id"], (chosen, samples[1]["id"])
    key("a", "KeyA", "a")
    wait_for("document.body.dataset.decisions === '1'", "the accept decision")
    key("n", "KeyN", "n")
    wait_for("document.activeElement === document.querySelector('#note')", "the note field")
    cdp("Input.insertText", text="grip looks right")
    key("Enter", "Enter", "\r")
    wait_for("document.body.dataset.decisions === '2'", "the note decision")
    # Back to the grid, the next sample, reject.
    key("Escape", "Escape")
    key("ArrowRight")
    rejected = js("samples[sel].id")
    key("r", "KeyR", "r")
    wait_for("document.body.dataset.decisions === '3'", "the reject decision")
    ws.close()
finally:
    chrome.kill()
    chrome.wait()
    shutil.rmtree(profile, ignore_errors=True)

# After a restart: query, the page's data, and the review shards themselves agree.
stop_server(server)
out = subprocess.run([freehoi, "query", store, "--where", "review=accepted"], check=True,
                     capture_output=True, text=True).stdout.split()
assert out == [chosen], (out, chosen)
out = subprocess.run([freehoi, "query", store, "--where", "review=rejected"], check=True,
                     capture_output=True, text=True).stdout.split()
assert out == [rejected], (out, rejected)
server, url = start_server()
base, token = url.split("/?token=")
after = {s["id"]: s for s in json.loads(http(base + "/api/samples?token=" + token)[1])}
assert after[chosen]["review"] == "accepted" and after[chosen]["note"] == "grip looks right", after[chosen]
assert after[rejected]["review"] == "rejected", after[rejected]
stop_server(server)

shards = sorted(os.listdir(os.path.join(store, "reviews")))
assert shards == ["review-000000.h5", "review-000001.h5", "review-000002.h5"], shards
with h5py.File(os.path.join(store, "reviews", shards[1]), "r") as f:
    assert f.attrs["freehoi_format"] == b"freehoi-review-shard"
    assert [str(x) for x in f["entity_id"][:]] == [chosen]
    assert list(f["verdict"][:]) == [1]
    assert f["note"][0].decode() == "grip looks right"
# The Python package sees the same verdicts.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import freehoi as fh  # noqa: E402
py = fh.Store(store)
assert [str(i) for i in py.query("review=accepted")] == [chosen]
assert [str(i) for i in py.query("review=rejected")] == [rejected]
assert len(py.query("review=none")) == len(samples) - 2
ix = py.index()
assert ix["review_note"][list(map(str, ix["entity_id"])).index(chosen)] == "grip looks right"
print(f"review page: {cards} renders shown, decisions {chosen} accepted (with note) and "
      f"{rejected} rejected survive a restart; screenshot {work}/review-grid.png")
