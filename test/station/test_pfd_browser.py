"""The PFD page in a real browser (Debian's chromium, headless, driven by Playwright) on a
real-time graph whose pilot is the page: the horizon and the tapes follow the state, keys and a
virtual gamepad move /pilot/hand and then the aircraft, and a page that loses the focus takes the
hand off the stick. Instants are picked by flight state (altitude, speed), never by clock time;
the screenshot of the page in flight is written to docs/pfd.png when TILTWING_SHOTS=1."""

import asyncio
import math
import os
import shutil
from pathlib import Path

import pytest
from station_graph import FoxgloveTestClient, StationGraph

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
playwright = pytest.importorskip("playwright.async_api", reason="playwright is not installed (requirements.txt)")
if CHROMIUM is None:
    pytest.skip(
        "no chromium on this machine (scripts/setup.sh installs Debian's chromium with apt-get when it runs as root)",
        allow_module_level=True,
    )

# a gamepad the page finds through the Gamepad API: the test moves its axes and buttons
VIRTUAL_PAD = """
window.__pad = {id: "virtual gamepad", index: 0, connected: true, mapping: "standard", timestamp: 0,
                axes: [0, 0, 0, 0], buttons: Array.from({length: 17}, () => ({pressed: false, value: 0}))};
navigator.getGamepads = () => [window.__pad];
"""
# how long to wait for a flight-state condition; generous for a loaded 2-core machine
WAIT_S = 60.0


class Watch:
    """The newest /fdm/state and /pilot/hand (of the graph in namespace ``ns``: /ns/fdm/state),
    decoded, from a Foxglove client of the station; keyed by their root-namespace names."""

    def __init__(self, client, ns: str = ""):
        from mcap_ros2._dynamic import generate_dynamic

        self.client, self.latest, self.by_seq = client, {}, {}
        self.decode = {
            ns + t: generate_dynamic(client.channels[ns + t]["schemaName"], client.channels[ns + t]["schema"])[
                client.channels[ns + t]["schemaName"]
            ]
            for t in ("/fdm/state", "/pilot/hand")
        }
        self.ns = ns

    async def run(self):
        while True:
            got = await self.client.recv(30.0)
            if got and got[0] in self.decode:
                topic = got[0][len(self.ns) :]
                msg = self.latest[topic] = self.decode[got[0]](got[2])
                if topic == "/fdm/state":
                    self.by_seq[msg.seq] = msg
                    self.by_seq.pop(msg.seq - 2000, None)

    async def until(self, what: str, cond, timeout_s: float = WAIT_S):
        loop = asyncio.get_running_loop()
        end = loop.time() + timeout_s
        while loop.time() < end:
            s, h = self.latest.get("/fdm/state"), self.latest.get("/pilot/hand")
            if s is not None and h is not None and cond(s, h):
                return s, h
            await asyncio.sleep(0.05)
        raise AssertionError(
            f"not reached within {timeout_s:g} s: {what}; state "
            f"{self.latest.get('/fdm/state')}, hand {self.latest.get('/pilot/hand')}"
        )


async def _drawn(page):
    return await page.evaluate("window.pfd.drawn")


async def _tape_and_readout(page, key: str, name: str) -> tuple[float, float]:
    """The value last drawn on a tape and the page's text readout of it (one draw sets both)."""
    v, text = await page.evaluate(f"[window.pfd.drawn.{key}, document.getElementById('ro-{name}').textContent]")
    return v, float(text)


async def _pixel(page, x: int, y: int):
    return await page.evaluate(
        f"Array.from(document.getElementById('pfd').getContext('2d').getImageData({x}, {y}, 1, 1).data)"
    )


def test_pfd_follows_the_state_and_flies_the_aircraft(tmp_path):
    from playwright.async_api import async_playwright

    graph = StationGraph(tmp_path, ROOT / "params")

    async def run():
        client = await FoxgloveTestClient.connect(graph.ws_url)
        await client.subscribe("/fdm/state", "/pilot/hand")
        watch = Watch(client)
        task = asyncio.create_task(watch.run())
        async with async_playwright() as p:
            browser = await p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
            page = await browser.new_page(viewport={"width": 1140, "height": 760})
            await page.add_init_script(VIRTUAL_PAD)
            await page.goto(graph.page_url)
            await page.click("#pfd")
            await page.wait_for_function("window.pfd.drawn.seq !== undefined", timeout=WAIT_S * 1000)

            # on the ground before any input: the hand is off, the horizon level, sky above, ground below
            s0, _ = await watch.until("a state", lambda s, h: True)
            d = await _drawn(page)
            assert d["h_m"] == pytest.approx(s0.altitude_m, abs=0.5)  # on the ground it hardly moves
            sky, ground = await _pixel(page, 460, 110), await _pixel(page, 460, 390)
            assert sky[2] > sky[0] and ground[0] > ground[2], (sky, ground)  # blue above, brown below

            # keys: r sets the heave switch to climb; the hand topic, then the aircraft, then the tape
            await page.keyboard.press("r")
            await watch.until("heave switch climb on /pilot/hand", lambda s, h: h.dh == 1.0)
            s, _ = await watch.until("climbed 3 m", lambda s, h: s.altitude_m > s0.altitude_m + 3.0)
            await page.wait_for_function(f"window.pfd.drawn.h_m > {s0.altitude_m + 3.0}", timeout=WAIT_S * 1000)
            h_tape, h_text = await _tape_and_readout(page, "h_m", "h")
            assert h_tape > s0.altitude_m + 3.0 and h_text == pytest.approx(h_tape, abs=0.006)  # 2 decimals
            await page.keyboard.press("v")  # heave switch to hold
            await watch.until("heave switch hold", lambda s, h: h.dh == 0.0)

            # a held key is the hand on the stick at 0.6 deflection (pfd.js), released: hand off
            await page.keyboard.down("w")
            await watch.until("key w on /pilot/hand", lambda s, h: h.hand_on and abs(h.position[0] - 0.6) < 1e-9)
            await page.keyboard.up("w")
            await watch.until("hand off after the key", lambda s, h: not h.hand_on)

            # the virtual gamepad: left stick forward -> stick x +1 -> the aircraft moves forward
            # (near the ground the HAT funnel eta = (h_HAT / 30 m)^2 scales the acceleration command
            # and the hover damping holds v^C_x = eta vdot_max / K_zeta: at h_HAT 10 m
            # 0.11 * 5 / 0.35 = 1.6 m/s for the full stick, hence 1 m/s as "it moves forward")
            await page.evaluate("window.__pad.axes[1] = -1.0")
            await watch.until("gamepad on /pilot/hand", lambda s, h: h.hand_on and h.position[0] > 0.99)
            s, _ = await watch.until("v^C_x above 1 m/s", lambda s, h: s.v_c_mps.x > 1.0)
            await page.wait_for_function("window.pfd.drawn.v_cx_mps > 1.0", timeout=WAIT_S * 1000)
            v_tape, v_text = await _tape_and_readout(page, "v_cx_mps", "v")
            assert v_tape > 1.0 and v_text == pytest.approx(v_tape, abs=0.006)  # 2 decimals
            # the horizon drawn is the attitude of the state it names (pitched to accelerate)
            d = await _drawn(page)
            drawn_state = watch.by_seq[d["seq"]]
            assert d["theta_deg"] == pytest.approx(math.degrees(drawn_state.euler_rad.y), abs=1e-9)
            assert d["phi_deg"] == pytest.approx(math.degrees(drawn_state.euler_rad.x), abs=1e-9)
            assert d["v_cx_mps"] == pytest.approx(drawn_state.v_c_mps.x, abs=1e-9)
            if os.environ.get("TILTWING_SHOTS"):
                await page.screenshot(path=str(ROOT / "docs" / "pfd.png"))
            await page.evaluate("window.__pad.axes[1] = 0.0")

            # the page loses the focus: the hand is off the stick, the heave switch at hold
            await page.evaluate("window.__pad.axes[1] = -1.0")
            await watch.until("gamepad again", lambda s, h: h.hand_on)
            await page.evaluate("window.dispatchEvent(new Event('blur'))")
            await watch.until("hand off after blur", lambda s, h: not h.hand_on and h.dh == 0.0)
            # and it stays off while the page is out of focus (the station's rate republishes it)
            await asyncio.sleep(0.5)
            assert not watch.latest["/pilot/hand"].hand_on
            # focus back, the hand on again; then the page is closed: its pagehide sends the hand
            # off (a page that just falls silent: the station's timeout, test_station_graph.py)
            await page.evaluate("window.dispatchEvent(new Event('focus'))")
            await watch.until("gamepad after focus", lambda s, h: h.hand_on)
            await page.close()
            await watch.until("hand off after close", lambda s, h: not h.hand_on and h.dh == 0.0)
            await browser.close()
        task.cancel()
        await client.close()

    try:
        asyncio.run(run())
    finally:
        assert graph.stop() == 0, graph.out.read_text(errors="replace")[-2000:]


def test_pfd_flies_a_namespaced_graph(tmp_path):
    """The same page, unchanged, on a graph under /a1 (tiltwing launch --namespace a1 --pilot
    browser): it draws /a1's state and its keys reach /a1/pilot/hand and then the aircraft."""
    from playwright.async_api import async_playwright

    ns = "/a1"
    graph = StationGraph(tmp_path, ROOT / "params", "--namespace", ns.strip("/"))

    async def run():
        client = await FoxgloveTestClient.connect(graph.ws_url)
        await client.subscribe(ns + "/fdm/state", ns + "/pilot/hand")
        watch = Watch(client, ns)
        task = asyncio.create_task(watch.run())
        async with async_playwright() as p:
            browser = await p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
            page = await browser.new_page(viewport={"width": 1140, "height": 760})
            await page.goto(graph.page_url)
            await page.click("#pfd")
            await page.wait_for_function("window.pfd.drawn.seq !== undefined", timeout=WAIT_S * 1000)
            s0, _ = await watch.until("a state", lambda s, h: True)
            await page.keyboard.press("r")  # heave switch to climb
            await watch.until(f"heave switch climb on {ns}/pilot/hand", lambda s, h: h.dh == 1.0)
            await watch.until("climbed 3 m", lambda s, h: s.altitude_m > s0.altitude_m + 3.0)
            await page.wait_for_function(f"window.pfd.drawn.h_m > {s0.altitude_m + 3.0}", timeout=WAIT_S * 1000)
            await page.keyboard.press("v")
            await browser.close()
        task.cancel()
        await client.close()

    try:
        asyncio.run(run())
    finally:
        assert graph.stop() == 0, graph.out.read_text(errors="replace")[-2000:]
