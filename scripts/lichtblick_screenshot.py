#!/usr/bin/env python3
"""Screenshots of a run in Lichtblick (the open-source fork of Foxglove Studio, MPL-2.0), the
README's pictures of `--mcap` and `--foxglove`: headless Chromium driven over the DevTools
protocol opens Lichtblick's web build with a data source and `docs/foxglove-layout.json`, waits,
hides the left sidebar and saves the page.

Not part of the tests (it needs a Lichtblick web build, about 1.2 GB of node modules and two
minutes of webpack; see README, "Recordings for Foxglove"). Needs `websockets` (the ROS 2 test
venv, target/ros2-env, has it) and Debian's `chromium`.

    # Lichtblick's build served on 127.0.0.1:8090 with paper.mcap and foxglove-layout.json beside it
    python3 scripts/lichtblick_screenshot.py --app http://127.0.0.1:8090 \
        --mcap http://127.0.0.1:8090/paper.mcap --time 5 --out docs/figures/lichtblick_paper.png
    # a live run: gvdeploy run examples/paper.toml --foxglove --realtime
    python3 scripts/lichtblick_screenshot.py --app http://127.0.0.1:8090 \
        --ws ws://127.0.0.1:8765 --wait 14 --out docs/figures/lichtblick_live.png
"""

import argparse
import asyncio
import base64
import json
import subprocess
import time
import urllib.parse
import urllib.request

import websockets

PORT = 9333
HIDE_SIDEBAR = """(async () => {
  const b = [...document.querySelectorAll('button')]
    .find(e => e.getAttribute('aria-label') === 'Hide left sidebar');
  if (b) b.click();
  await new Promise(r => setTimeout(r, 2500));
  return b ? 'hidden' : 'no sidebar button';
})()"""


def page_url(args):
    """Lichtblick's URL: the data source, the layout and, for a file, the time to show."""
    if args.mcap:
        query = {"ds": "remote-file", "ds.url": args.mcap}
        seconds = int(args.time)
        query["time"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(seconds))
    else:
        query = {"ds": "foxglove-websocket", "ds.url": args.ws}
    query["layoutUrl"] = args.layout or f"{args.app}/foxglove-layout.json"
    return f"{args.app}/?{urllib.parse.urlencode(query)}"


def devtools_page():
    for _ in range(100):
        try:
            tabs = json.load(urllib.request.urlopen(f"http://127.0.0.1:{PORT}/json"))
            return next(t["webSocketDebuggerUrl"] for t in tabs if t["type"] == "page")
        except (OSError, StopIteration):
            time.sleep(0.2)
    raise SystemExit("chromium's DevTools endpoint did not come up")


async def shoot(url, out, wait, width, height):
    async with websockets.connect(devtools_page(), max_size=64 << 20) as ws:
        ids = iter(range(1, 1 << 30))

        async def call(method, **params):
            n = next(ids)
            await ws.send(json.dumps({"id": n, "method": method, "params": params}))
            while True:
                reply = json.loads(await ws.recv())
                if reply.get("id") == n:
                    if "error" in reply:
                        raise SystemExit(f"{method}: {reply['error']}")
                    return reply.get("result", {})

        await call("Page.enable")
        await call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                   deviceScaleFactor=1, mobile=False)
        await call("Page.navigate", url=url)
        await asyncio.sleep(wait)
        hidden = await call("Runtime.evaluate", expression=HIDE_SIDEBAR, awaitPromise=True,
                            returnByValue=True)
        shot = await call("Page.captureScreenshot", format="png")
        with open(out, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        text = await call("Runtime.evaluate", expression="document.body.innerText",
                          returnByValue=True)
        return hidden["result"].get("value"), text["result"].get("value", "")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--app", required=True, help="where Lichtblick's web build is served")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--mcap", help="URL of a recording (served with range requests)")
    src.add_argument("--ws", help="a live run's Foxglove WebSocket server")
    p.add_argument("--layout", help="URL of the layout (default: APP/foxglove-layout.json)")
    p.add_argument("--time", type=float, default=5.0, help="simulated time shown (s)")
    p.add_argument("--wait", type=float, default=20.0, help="seconds to let it load")
    p.add_argument("--size", default="1600x900")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    chromium = subprocess.Popen(
        ["chromium", "--headless", "--no-sandbox", "--no-first-run",
         "--disable-background-networking", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", f"--window-size={width},{height}",
         f"--remote-debugging-port={PORT}", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        hidden, text = asyncio.run(shoot(page_url(args), args.out, args.wait, width, height))
    finally:
        chromium.kill()
    print(f"{args.out}: sidebar {hidden}")
    # what the page said, for the record (alerts, panel titles, the data source)
    print(" | ".join(line for line in text.splitlines()[:12] if line.strip()))


if __name__ == "__main__":
    main()
