#!/usr/bin/python3
"""freehoi review against hostile and careless clients, on the real server (loopback only,
every loop bounded):
- a second server on a port in use is refused ("port P is in use", exit 1), and the first
  keeps answering;
- --host ::1 prints its URL with brackets; --host 0.0.0.0 warns;
- 60 connections that send half a request and wait do not keep anyone else out; more than the
  connection limit are answered 503 at once, and served again once the slow ones time out;
- a client that trickles its request a byte at a time is cut off at the request deadline;
- a 50 MB body is refused (413) and writes nothing; a note over the limit is refused (400);
- an id the store does not hold is 404 on every route.

usage: test_review_hostile.py FREEHOI_BIN SOURCE_DIR WORK_DIR
"""
import atexit
import json
import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import time

freehoi, source, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
store = os.path.join(work, "store")
subprocess.run([freehoi, "import-meshes", os.path.join(source, "tests/fuzz/template"), "--out", store,
                "--points", "64", "--no-progress"], check=True, stdout=subprocess.DEVNULL)
REQUEST_SECONDS = 10  # ReviewServerOptions::request_seconds
MAX_CONNECTIONS = 64  # ReviewServerOptions::max_connections


servers = []


@atexit.register
def kill_servers():  # a failed assertion leaves no server behind
    for p in servers:
        if p.poll() is None:
            p.kill()


def start(*args):
    p = subprocess.Popen([freehoi, "review", store, *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    servers.append(p)
    for _ in range(3):
        line = p.stdout.readline()
        if "http://" in line:
            return p, line.strip()
    p.kill()
    raise SystemExit(f"freehoi review {args} printed no URL: {p.stderr.read()}")


def stop(p):
    p.send_signal(signal.SIGINT)
    assert p.wait(timeout=REQUEST_SECONDS + 10) == 0, "freehoi review did not stop on SIGINT"
    return p.stderr.read()


def connect(port, family=socket.AF_INET, host="127.0.0.1"):
    s = socket.socket(family, socket.SOCK_STREAM)
    s.settimeout(5)
    s.connect((host, port))
    return s


def request(port, raw, family=socket.AF_INET, host="127.0.0.1", timeout=5):
    """Sends raw bytes, returns (status, body) of the answer (status 0: the server closed)."""
    s = connect(port, family, host)
    s.settimeout(timeout)
    try:
        s.sendall(raw)
    except (BrokenPipeError, ConnectionResetError):
        pass
    data = b""
    try:
        while True:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
    except (ConnectionResetError, socket.timeout):
        pass
    s.close()
    if not data.startswith(b"HTTP/1.1 "):
        return 0, data
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head.split()[1]), body


def get(port, path, **kw):
    return request(port, f"GET {path} HTTP/1.1\r\nHost: x\r\n\r\n".encode(), **kw)


def post(port, path, body, headers=""):
    raw = (f"POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n{headers}"
           f"Content-Length: {len(body)}\r\n\r\n").encode() + body
    return request(port, raw)


server, url = start()
port = int(url.split(":")[2].split("/")[0])
token = url.split("token=")[1]
samples = f"/api/samples?token={token}"
status, body = get(port, samples)
assert status == 200, (status, body)
ids = [s["id"] for s in json.loads(body)]
assert ids, body

# A second server on the same port is refused, and the first is the one that answers.
second = subprocess.run([freehoi, "review", store, "--port", str(port)], capture_output=True,
                        text=True, timeout=30)
assert second.returncode == 1 and f"port {port} is in use" in second.stderr, (second.returncode, second.stderr)
for _ in range(20):
    assert get(port, samples)[0] == 200

# Unknown ids: 404 on every route (not 500); a malformed id stays 400.
assert get(port, f"/api/sample/12345?token={token}")[0] == 404
assert get(port, f"/api/render/12345.png?token={token}")[0] == 404
decide = f"/api/decide?token={token}"
hdr = f"X-Freehoi-Token: {token}\r\n"
status, body = post(port, decide, b'{"id": "12345", "verdict": "accepted"}', hdr)
assert status == 404 and b"not in the store" in body, (status, body)
assert get(port, f"/api/sample/99999999999999999999999?token={token}")[0] == 400

# Bodies and notes are capped; nothing is written for a refused decision.
reviews = os.path.join(store, "reviews")
shards_before = sorted(os.listdir(reviews)) if os.path.isdir(reviews) else []
big = json.dumps({"id": ids[0], "verdict": "accepted", "note": "x" * (50 << 20)}).encode()
status, _ = post(port, decide, big, hdr)
assert status == 413, status
long_note = json.dumps({"id": ids[0], "verdict": "accepted", "note": "é" * 2500}).encode()
status, body = post(port, decide, long_note, hdr)
assert status == 400 and b"4096" in body, (status, body)
after = sorted(os.listdir(reviews)) if os.path.isdir(reviews) else []
assert after == shards_before, (shards_before, after)
status, body = post(port, decide, json.dumps({"id": ids[0], "verdict": "accepted", "note": "ok"}).encode(), hdr)
assert status == 200, (status, body)

# 60 connections that send half a request and wait: others are still served at once.
half = f"GET {samples} HTTP/1.1\r\nHost: x\r\n".encode()  # no blank line: never complete
slow = []
t0 = time.monotonic()
for _ in range(60):
    s = connect(port)
    s.sendall(half)
    slow.append(s)
time.sleep(0.5)
t = time.monotonic()
status, _ = get(port, samples)
served_in = time.monotonic() - t
assert status == 200 and served_in < 3, (status, served_in)

# Beyond the connection limit: answered 503 at once, not left hanging.
extra = [connect(port) for _ in range(MAX_CONNECTIONS - 60 + 6)]
time.sleep(0.5)
busy = 0
for s in extra:
    ready, _, _ = select.select([s], [], [], 0.5)
    if ready and s.recv(100).startswith(b"HTTP/1.1 503"):
        busy += 1
assert busy >= 5, f"{busy} of {len(extra)} connections beyond the limit were told 503"
t = time.monotonic()
status, _ = get(port, samples)  # 503 at the limit (200 if a slot freed meanwhile): never a hang
assert status in (503, 200) and time.monotonic() - t < 3, (status, time.monotonic() - t)

# The slow connections are closed at their deadline; then everyone is served again.
for s in slow:
    ready, _, _ = select.select([s], [], [], REQUEST_SECONDS + 5 - (time.monotonic() - t0))
    assert ready, "a half request outlived the request deadline"
    try:
        got = s.recv(100)  # b"" or an error status, then the close
    except ConnectionResetError:
        got = b""
    assert not got.startswith(b"HTTP/1.1 200"), got
    s.close()
closed_after = time.monotonic() - t0
assert closed_after < REQUEST_SECONDS + 5, closed_after
for s in extra:
    s.close()
for _ in range(40):
    if get(port, samples)[0] == 200:
        break
    time.sleep(0.25)
else:
    raise AssertionError("not served again after the slow connections timed out")

# A request trickled a byte at a time is cut off at the deadline, not served forever.
s = connect(port)
start_t = time.monotonic()
line = f"GET {samples} HTTP/1.1\r\nHost: x\r\nX-Pad: {'a' * 4000}\r\n\r\n".encode()
cut = None
for i, byte in enumerate(line):
    try:
        s.send(bytes([byte]))
    except (BrokenPipeError, ConnectionResetError):
        cut = time.monotonic() - start_t
        break
    ready, _, _ = select.select([s], [], [], 0.2)
    if ready:
        try:
            got = s.recv(100)
        except ConnectionResetError:
            got = b""
        assert not got.startswith(b"HTTP/1.1 200"), got
        cut = time.monotonic() - start_t
        break
    if time.monotonic() - start_t > REQUEST_SECONDS + 5:
        break
s.close()
assert cut is not None and REQUEST_SECONDS - 1 < cut < REQUEST_SECONDS + 3, cut
assert get(port, samples)[0] == 200
stop(server)

# IPv6 loopback: the URL has brackets and works.
if socket.has_ipv6 and os.path.exists("/proc/net/if_inet6"):
    v6, url6 = start("--host", "::1")
    assert url6.startswith("http://[::1]:"), url6
    p6 = int(url6.split("]:")[1].split("/")[0])
    path6 = f"/api/samples?token={url6.split('token=')[1]}"
    assert get(p6, path6, family=socket.AF_INET6, host="::1")[0] == 200
    assert "warning" not in stop(v6)

# Every interface: served, with a warning on stderr.
anyhost, url_any = start("--host", "0.0.0.0")
assert "is not a loopback address" in stop(anyhost)
loop, _ = start("--host", "localhost")
assert "warning" not in stop(loop)
print(f"review server: second server refused; 60 half requests: served in {served_in:.2f} s; "
      f"{busy} over the limit told 503; half requests closed by {closed_after:.1f} s; trickle cut "
      f"at {cut:.1f} s; 50 MB body 413; unknown id 404")
