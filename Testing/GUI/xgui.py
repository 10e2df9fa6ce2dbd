"""The hands and eyes of the GUI tests: drive the real `paraview` on an X
display as a user would (mouse clicks and key presses through the X server,
with xdotool) and look at what the user sees (the X server's own picture of
the ParaView window, with xwd). Nothing here talks to ParaView any other way.

Facts this relies on (Xvfb without a window manager, Debian's ParaView 5.11):
- ParaView's main window uses a 32-bit visual; `xwd -root` renders it into
  the 24-bit root with wrong colours and stale contents, so the window is
  captured by id (`xwd -id`), which gives its true pixels.
- With a fresh HOME ParaView opens its modal "Welcome to ParaView" dialog
  at start-up; until it is closed (Escape, as a user would) every click on
  the main window is ignored.
- The VCR buttons (First, Previous, Reverse, Play, Next, Last, Loop) are the
  row of light-green icons in the top tool bar; they are found by colour,
  not by hard-coded positions.
"""
import hashlib
import os
import struct
import signal
import subprocess
import sys
import time

import numpy as np

# The bubble colour of the example states and scripts/demo.py
# ([0.05, 0.25, 0.85] as 8-bit), the target's TargetMask LUT gray (0.78),
# and the view background.
BUBBLE_RGB = (13, 64, 217)
TARGET_RGB = (199, 199, 199)
WHITE_RGB = (255, 255, 255)
# The frame ParaView draws around the active view.
FRAME_RGB = (0, 0, 255)


def _run(cmd, timeout=30, check=True):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                       universal_newlines=True)
    if check and r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r.stdout


def read_xwd(data):
    """An xwd dump (bytes, 32 bits per pixel, as Xvfb at depth 24/32
    writes) -> (H, W, 3) uint8 RGB array."""
    header = struct.unpack(">25I", data[:100])
    header_size, width, height = header[0], header[4], header[5]
    bits_per_pixel, bytes_per_line, ncolors = header[11], header[12], header[19]
    byte_order = header[7]
    if bits_per_pixel != 32:
        raise RuntimeError("xwd: %d bits per pixel, only 32 is handled" % bits_per_pixel)
    offset = header_size + ncolors * 12
    raw = np.frombuffer(data, dtype=np.uint8, count=bytes_per_line * height, offset=offset)
    px = raw.reshape(height, bytes_per_line)[:, :width * 4].reshape(height, width, 4)
    # LSBFirst (0): bytes are B, G, R, X; MSBFirst: X, R, G, B.
    return np.ascontiguousarray(px[:, :, [2, 1, 0]] if byte_order == 0 else px[:, :, [1, 2, 3]])


def write_png(rgb, path):
    """(H, W, 3) uint8, row 0 at the top -> PNG (through VTK's writer)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    flipped = np.ascontiguousarray(rgb[::-1])
    image = vtkImageData()
    image.SetDimensions(flipped.shape[1], flipped.shape[0], 1)
    image.GetPointData().SetScalars(numpy_to_vtk(flipped.reshape(-1, 3), deep=1))
    w = vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputData(image)
    w.Write()


class Window(object):
    def __init__(self, wid, name, x, y, width, height):
        self.id, self.name = wid, name
        self.x, self.y, self.width, self.height = x, y, width, height

    def __repr__(self):
        return "Window(%s %r %dx%d+%d+%d)" % (self.id, self.name, self.width, self.height,
                                              self.x, self.y)


def viewable_windows():
    """Top-level windows that are mapped and viewable, with their titles."""
    out = []
    for line in _run(["xwininfo", "-root", "-children"]).splitlines():
        line = line.strip()
        if not line.startswith("0x") or '"' not in line:
            continue
        wid = line.split()[0]
        name = line.split('"')[1]
        try:
            info = _run(["xwininfo", "-id", wid], check=False)
        except subprocess.TimeoutExpired:
            continue
        if "IsViewable" not in info:
            continue
        vals = {}
        for key in ("Absolute upper-left X", "Absolute upper-left Y", "Width", "Height"):
            for l in info.splitlines():
                if l.strip().startswith(key + ":"):
                    vals[key] = int(l.split(":")[1])
        if len(vals) == 4:
            out.append(Window(wid, name, vals["Absolute upper-left X"], vals["Absolute upper-left Y"],
                              vals["Width"], vals["Height"]))
    return out


def find_window(prefix):
    for w in viewable_windows():
        if w.name.startswith(prefix):
            return w
    return None


def capture(window):
    """The window's pixels as the X server holds them: (H, W, 3) RGB."""
    data = subprocess.run(["xwd", "-id", window.id, "-silent"], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, timeout=30).stdout
    if len(data) < 100:
        raise RuntimeError("xwd could not capture window %s" % window.id)
    return read_xwd(data)


def click(window, x, y, button=1):
    """A real pointer click at (x, y) in the window's coordinates."""
    _run(["xdotool", "mousemove", str(window.x + x), str(window.y + y)])
    time.sleep(0.15)
    _run(["xdotool", "click", str(button)])


def move(window, x, y):
    """Moves the pointer to (x, y) in the window's coordinates (off a
    button, so that its hover highlight goes away)."""
    _run(["xdotool", "mousemove", str(window.x + x), str(window.y + y)])


def key(*keys):
    _run(["xdotool", "key", "--delay", "60"] + list(keys))


def type_text(text):
    _run(["xdotool", "type", "--delay", "25", text])


def colour_mask(rgb, colour, tol=6):
    return np.all(np.abs(rgb.astype(np.int16) - np.array(colour, np.int16)) <= tol, axis=2)


def dilate(mask, r):
    """Binary dilation by a (2r+1)^2 square, with numpy shifts only."""
    out = mask.copy()
    h, w = mask.shape
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx == 0 and dy == 0:
                continue
            src = mask[max(0, -dy):h - max(0, dy), max(0, -dx):w - max(0, dx)]
            out[max(0, dy):h - max(0, -dy), max(0, dx):w - max(0, -dx)] |= src
    return out


def vcr_buttons(rgb):
    """Centres (x, y) of the seven VCR buttons, found as the row of seven
    light-green icons, evenly spaced, in the tool bars at the top."""
    top = rgb[:130].astype(np.int16)
    r, g, b = top[:, :, 0], top[:, :, 1], top[:, :, 2]
    green = (g > 150) & (g - r > 25) & (g - b > 40)
    for y0 in range(0, 130 - 20, 2):
        band = green[y0:y0 + 20]
        cols = np.where(band.any(axis=0))[0]
        if len(cols) < 20:
            continue
        blobs, start, prev = [], cols[0], cols[0]
        for c in cols[1:]:
            if c > prev + 3:
                blobs.append((start, prev))
                start = c
            prev = c
        blobs.append((start, prev))
        centres = [0.5 * (a + z) for a, z in blobs if z - a >= 6]
        for i in range(len(centres) - 6):
            run = centres[i:i + 7]
            gaps = np.diff(run)
            if gaps.min() > 20 and gaps.max() < 45 and gaps.max() - gaps.min() < 12:
                rows = np.where(band[:, int(blobs[0][0]):].any(axis=1))[0]
                yc = y0 + int(0.5 * (rows.min() + rows.max())) if len(rows) else y0 + 10
                names = ("first", "previous", "reverse", "play", "next", "last", "loop")
                return dict(zip(names, [(int(round(x)), yc) for x in run]))
    return None


def render_view_box(rgb):
    """(x0, y0, x1, y1), exclusive ends, of the active render view: ParaView
    frames the active view with a pure blue line (a few pixels wide); the
    box is what lies inside it. None when no such frame is on screen."""
    frame = colour_mask(rgb, FRAME_RGB, 10)
    ys, xs = np.where(frame)
    if len(xs) < 200:
        return None
    x0, x1, y0, y1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
    while x1 - x0 > 20 and frame[y0:y1, x0].mean() > 0.5:
        x0 += 1
    while x1 - x0 > 20 and frame[y0:y1, x1 - 1].mean() > 0.5:
        x1 -= 1
    while y1 - y0 > 20 and frame[y0, x0:x1].mean() > 0.5:
        y0 += 1
    while y1 - y0 > 20 and frame[y1 - 1, x0:x1].mean() > 0.5:
        y1 -= 1
    if x1 - x0 <= 20 or y1 - y0 <= 20:
        return None
    return int(x0), int(y0), int(x1), int(y1)


def curve_on_outline(view, tol=3):
    """How the bubble curve sits on the target's outline in a render-view
    picture: returns a dict with
      bubble_px         pixels of the bubble colour
      on_outline        fraction of them with both the target gray and the
                        white background within tol pixels
      outline_covered   fraction of the target's outline pixels (gray next to
                        white, or covered) that have the bubble within tol
      inside_fraction   fraction of bubble pixels with no white within tol
                        (a curve well inside the target, like a circle seed)
      outside_fraction  fraction of bubble pixels with no gray within tol
                        (a curve outside the target)
    """
    blue = colour_mask(view, BUBBLE_RGB, 40)
    gray = colour_mask(view, TARGET_RGB, 6)
    white = colour_mask(view, WHITE_RGB, 6)
    n = int(blue.sum())
    near_gray, near_white = dilate(gray, tol), dilate(white, tol)
    near_blue = dilate(blue, tol)
    # The outline: gray pixels touching white, plus what the curve covers
    # between them (gray-or-blue pixels next to white).
    outline = (gray | blue) & dilate(white, 1) & ~white
    outline &= dilate(gray, 2)
    m = int(outline.sum())
    return {
        "bubble_px": n,
        "on_outline": float((blue & near_gray & near_white).sum()) / n if n else 0.0,
        "outline_covered": float((outline & near_blue).sum()) / m if m else 0.0,
        "inside_fraction": float((blue & ~near_white).sum()) / n if n else 0.0,
        "outside_fraction": float((blue & ~near_gray).sum()) / n if n else 1.0,
    }


def foam_on_outline(view, tol=3):
    """How a foam (films coloured by bubble, any saturated colour) sits on
    the target in a render-view picture: returns a dict with
      film_px           pixels of saturated colour (the films)
      outside_fraction  fraction of them with no target gray within tol
                        (a film outside the target)
      outline_covered   fraction of the target's outline pixels that have a
                        film within tol (the outer films on the outline)
    The inner walls lie inside the target, so unlike curve_on_outline no
    share of the film pixels is required to be on the outline."""
    v = view.astype(np.int16)
    films = (v.max(axis=2) - v.min(axis=2)) > 80
    gray = colour_mask(view, TARGET_RGB, 6)
    white = colour_mask(view, WHITE_RGB, 6)
    n = int(films.sum())
    outline = (gray | films) & dilate(white, 1) & ~white
    outline &= dilate(gray, 3)  # a 3 px film can cover the whole strip between gray and white
    m = int(outline.sum())
    return {
        "film_px": n,
        "outside_fraction": float((films & ~dilate(gray, tol)).sum()) / n if n else 1.0,
        "outline_covered": float((outline & dilate(films, tol)).sum()) / m if m else 0.0,
    }


def silhouette(view, tol=12):
    """The 3D bubble's silhouette against the view background (the most
    common colour of the picture, which is mostly background; its outermost
    pixels can be the active view's frame): returns a dict with
      px        pixels that are not background
      aspect    width / height of their bounding box (1 for a sphere)
      fill      px / (pi/4 width height): 1 for a disk, less for other shapes"""
    view = view[4:-4, 4:-4]  # without the active view's frame
    colours, counts = np.unique(view.reshape(-1, 3), axis=0, return_counts=True)
    bg = colours[np.argmax(counts)].astype(np.int16)
    mask = np.any(np.abs(view.astype(np.int16) - bg) > tol, axis=2)
    n = int(mask.sum())
    if n == 0:
        return {"px": 0, "aspect": 0.0, "fill": 0.0}
    ys, xs = np.nonzero(mask)
    w, h = int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)
    return {"px": n, "aspect": float(w) / h, "fill": n / (np.pi / 4.0 * w * h)}


def foam3d(view, tol=12):
    """A translucent 3D foam with its Plateau borders drawn as gold tubes
    (on a plain background): returns a dict with
      px         pixels that are not background (films and borders)
      border_px  gold pixels (red and green well above blue: the tubes,
                 lit or in shade; the films show their interference
                 colours, translucent over the dark background: the
                 state keeps them off first-order yellow, about 350 nm,
                 which this would count)"""
    view = view[4:-4, 4:-4]  # without the active view's frame
    colours, counts = np.unique(view.reshape(-1, 3), axis=0, return_counts=True)
    bg = colours[np.argmax(counts)].astype(np.int16)
    rgb = view.astype(np.int16)
    shape = np.any(np.abs(rgb - bg) > tol, axis=2)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    gold = shape & (r > 120) & (g > 80) & (r - b > 90) & (g - b > 50)
    return {"px": int(shape.sum()), "border_px": int(gold.sum())}


def bubble_in_target(view, tol=12, saturation=16):
    """A coloured 3D bubble inside a translucent gray target (both on a plain
    background): the target's projection is every pixel that is not
    background (the bubble inside it included), the bubble's the saturated
    ones (the gray target and a dark background have R = G = B nearly).
    Returns a dict with
      shape_px   pixels of the projection (target and bubble)
      bubble_px  saturated pixels
      fill       bubble_px / shape_px: 1 when the bubble fills the projection
      shape      the projection's boolean mask (to compare frames)"""
    view = view[4:-4, 4:-4]  # without the active view's frame
    colours, counts = np.unique(view.reshape(-1, 3), axis=0, return_counts=True)
    bg = colours[np.argmax(counts)].astype(np.int16)
    rgb = view.astype(np.int16)
    shape = np.any(np.abs(rgb - bg) > tol, axis=2)
    bubble = shape & ((rgb.max(axis=2) - rgb.min(axis=2)) > saturation)
    n = int(shape.sum())
    return {"shape_px": n, "bubble_px": int(bubble.sum()),
            "fill": float(bubble.sum()) / n if n else 0.0, "shape": shape}


def colour_count(view, saturation=60, step=32):
    """Distinct saturated colours in a picture (RGB quantised by `step`,
    each kept if it covers at least 200 pixels): how many bubbles of their
    own colour show."""
    rgb = view[4:-4, 4:-4].astype(np.int16)
    sat = (rgb.max(axis=2) - rgb.min(axis=2)) > saturation
    q = (rgb[sat] // step).reshape(-1, 3)
    if len(q) == 0:
        return 0
    _, counts = np.unique(q, axis=0, return_counts=True)
    return int((counts >= 200).sum())


def compare_with_baseline(rgb, baseline, tempdir, threshold, name):
    """vtkTesting on the picture (written to tempdir/name.png) against a
    baseline PNG; True only on PASSED. A missing baseline leaves the
    candidate in tempdir and returns False."""
    from vtkmodules.vtkTestingRendering import vtkTesting
    candidate = os.path.join(tempdir, name + ".png")
    write_png(rgb, candidate)
    if not os.path.isfile(baseline):
        print("no baseline %s; candidate written to %s (look at it, then copy it there)"
              % (baseline, candidate))
        return False
    t = vtkTesting()
    for a in ("-V", baseline, "-T", tempdir):
        t.AddArgument(a)
    result = t.RegressionTest(candidate, threshold)
    print("\nimage comparison of %s against %s (threshold %g): %s"
          % (candidate, baseline, threshold, "PASSED" if result == vtkTesting.PASSED else "FAILED"))
    return result == vtkTesting.PASSED


def wait_for(what, fn, timeout, interval=0.3):
    """fn() until it returns something truthy, or None after timeout s."""
    end = time.time() + timeout
    while time.time() < end:
        v = fn()
        if v:
            return v
        time.sleep(interval)
    print("timed out after %.0f s waiting for %s" % (timeout, what))
    return None


def start_paraview(cmd, cwd, out, extra_env=None):
    """Starts cmd (a paraview command line) in cwd as a first-time user
    would: the caller's environment without any BUBBLEFLOW_* variable and
    with a fresh HOME (out/home), plus extra_env. Output goes to
    out/paraview.log."""
    env = dict((k, v) for k, v in os.environ.items() if not k.startswith("BUBBLEFLOW_"))
    env.pop("XDG_CONFIG_HOME", None)
    env["HOME"] = os.path.join(out, "home")
    os.makedirs(env["HOME"], exist_ok=True)
    env.update(extra_env or {})
    print("running in %s: PV_PLUGIN_PATH=%s %s" % (cwd, env.get("PV_PLUGIN_PATH", ""), " ".join(cmd)))
    sys.stdout.flush()
    log = open(os.path.join(out, "paraview.log"), "w")
    return subprocess.Popen(cmd, cwd=cwd, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


class Gui(object):
    """One running paraview: its main window, pictures of its render view,
    the first-run dialog, waiting for the picture to settle, quitting."""

    def __init__(self, proc, out):
        self.proc, self.out = proc, out
        self.main = None

    def alive(self):
        return self.proc.poll() is None

    def view(self):
        """(full window picture, render view picture or None)."""
        full = capture(self.main)
        box = render_view_box(full)
        if box is None:
            return full, None
        x0, y0, x1, y1 = box
        return full, full[y0:y1, x0:x1]

    def save(self, rgb, name):
        write_png(rgb, os.path.join(self.out, name + ".png"))

    def dismiss_welcome(self):
        """Closes ParaView's first-run Welcome dialog (modal) with Escape."""
        w = wait_for("the Welcome dialog", lambda: find_window("Welcome to ParaView"), 15)
        if w is None:
            print("note: no Welcome dialog appeared")
            return True
        for _ in range(10):
            key("Escape")
            if wait_for("the Welcome dialog to close",
                        lambda: find_window("Welcome to ParaView") is None, 2):
                return True
        return False

    def settle(self, seconds, timeout):
        """Waits until the render view has not changed for `seconds`;
        returns (full, view, number of distinct views seen)."""
        seen, last, last_change = set(), None, time.time()
        end = time.time() + timeout
        full = view = None
        while time.time() < end and self.alive():
            full, view = self.view()
            h = hashlib.sha1(view.tobytes()).hexdigest() if view is not None else None
            if h != last:
                seen.add(h)
                last, last_change = h, time.time()
            elif time.time() - last_change >= seconds:
                return full, view, len(seen)
            time.sleep(0.2)
        return full, view, len(seen)

    def open_main_window(self, timeout=90):
        self.main = wait_for("the ParaView main window", lambda: find_window("ParaView 5.11"), timeout)
        return self.main

    def quit(self, timeout=60):
        """Ctrl+Q, as a user quits; ParaView's exit status (None: hung).
        Without a window manager the keyboard goes to the window last
        clicked, so first a click on the inert middle of the status bar."""
        click(self.main, self.main.width // 3, self.main.height - 8)
        time.sleep(0.3)
        key("ctrl+q")
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def kill(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()


# ----------------------------------------------------------------- verdicts
failures = []


def check(cond, what):
    """Prints one check; a failed one is remembered for run_checked()."""
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def run_checked(drive, args):
    """The GUI tests' frame: an X display, an emptied args.out, drive(args,
    out), then the list of failed checks; returns the exit status."""
    from xdisplay import wait_for_display
    if not wait_for_display():
        return 1
    out = os.path.abspath(args.out)
    import shutil
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    try:
        drive(args, out)
    except Exception as e:  # a broken harness is a failed test, with the reason
        import traceback
        traceback.print_exc()
        failures.append("exception: %s" % e)
    for f in failures:
        print("FAIL:", f)
    print("PASSED" if not failures else "FAILED (%d checks; pictures in %s)" % (len(failures), out))
    return 1 if failures else 0

