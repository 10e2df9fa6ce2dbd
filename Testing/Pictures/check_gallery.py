"""Pictures.Gallery: runs ./scripts/gallery as a user types it (from the
current working directory, with the environment ctest gives), then checks
what a reader of README sees in the pictures it wrote (the gallery, the
strip, the GIF, the moving-target strip motion.png, the morph strip
morph.png, the 3D film strip film3d.png, the 3D foam pair foam3d.png and
the 3D word pair word3d.png, the 2D word with open counters word.png and
the moving foam strip foam_motion.png, check_gallery_foam.py); then checks
that --no-motion, --no-morph, --no-film3d, --no-foam3d, --no-word3d,
--no-word and --no-foam-motion skip those seven, and that a missing target fails with a message naming it and
writes nothing.

    pvpython check_gallery.py --gallery SOURCE/scripts/gallery --out DIR
        [--targets NAME...] [--flow NAME] [--gif-frames N] [--ffprobe PATH]
        [--morph-series SERIES]

Needs numpy and matplotlib (pvpython has both) and no display: the gallery
script starts its own Xvfb. The expected geometry is the fixed layout that
scripts/gallery.py documents (cells of 300 px in rows of 3, ...).
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np

import check_gallery_foam  # word.png and foam_motion.png

# scripts/gallery.py's layout.
CELL, COLUMNS, MARGIN, GAP, LABEL, TITLE = 300, 3, 12, 12, 28, 36
INSET, INSET_PAD = 84, 4
STRIP_CELL, STRIP_FRAMES = 220, 6
FILM3D_FRAMES = 4  # film3d.png: the jack's soap film at t = 5, 12, 20, 60
# foam3d.png: the 3D foam's seed and the relaxed foam, side by side in cells
# of FOAM3D_CELL px on scripts/gallery.py's dark background (demo3d's).
FOAM3D_CELL, FOAM3D_FRAMES = 400, 2
FOAM3D_BACKGROUND = np.array([20, 23, 31])  # [0.08, 0.09, 0.12]
GIF_SIZE = 256
# motion.png: 6 frames over the motion of Data/Examples/bubbleflow_motion.py
# (star.png 30 px left, 40 px up and turned 45 degrees counter-clockwise);
# at 220 px per 1.04 x 256 image px that is (-24.8, -33.0) px in the strip.
MOTION_FRAMES = 6
MOTION_SHIFT = (-30.0 * STRIP_CELL / (1.04 * 256), -40.0 * STRIP_CELL / (1.04 * 256))
MOTION_TURN = 45.0
# morph.png: the seed, then per keyframe of the series its settled end and,
# before the next one, the middle of the blend: 2 x keyframes frames.
DEFAULT_SERIES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "Data", "Examples", "bubbleflow_morph.png.series")
# The rendered colours: bubble [0.05, 0.25, 0.85], target 0.78 gray, white.
BLUE = np.array([13, 64, 217])

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def run(cmd, timeout):
    print("running (in %s): %s" % (os.getcwd(), " ".join(cmd)))
    sys.stdout.flush()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, ""
    sys.stdout.write(p.stdout)
    return p.returncode, p.stdout


def read_rgb(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    img = plt.imread(path)
    if img.dtype != np.uint8:
        img = np.round(img * 255.0).astype(np.uint8)
    return img[:, :, :3].astype(int)


def grid_size(n, cell, columns):
    cols = min(columns, n)
    rows = int(math.ceil(n / float(cols)))
    return (2 * MARGIN + cols * cell + (cols - 1) * GAP,
            TITLE + MARGIN + rows * (cell + LABEL) + (rows - 1) * GAP + MARGIN, cols)


def cell_of(img, k, cell, cols):
    r, c = divmod(k, cols)
    x = MARGIN + c * (cell + GAP)
    y = TITLE + MARGIN + r * (cell + LABEL + GAP)
    return img[y:y + cell, x:x + cell]


def masks(cell):
    r, g, b = cell[:, :, 0], cell[:, :, 1], cell[:, :, 2]
    spread = cell.max(axis=2) - cell.min(axis=2)
    blue = (np.abs(cell - BLUE).max(axis=2) <= 40)
    white = cell.min(axis=2) >= 245
    gray = (spread <= 6) & (r >= 185) & (r <= 212)
    # Inset colours (viridis): clearly coloured, neither the bubble's blue
    # nor its blends with white and gray (which stay bluish).
    bluish = (b > r + 60) & (b > g + 40)
    coloured = (spread > 40) & ~bluish
    return blue, white, gray, coloured


def near(mask, radius):
    """Pixels within `radius` (Chebyshev) of a True pixel of mask."""
    k = 2 * radius + 1
    s = np.pad(mask.astype(np.int32), radius + 1).cumsum(0).cumsum(1)
    h, w = mask.shape
    box = s[k:k + h, k:k + w] - s[:h, k:k + w] - s[k:k + h, :w] + s[:h, :w]
    return box > 0


def corner_boxes(n):
    s = INSET + 2 * INSET_PAD
    return {"top-right": (0, n - s), "top-left": (0, 0),
            "bottom-right": (n - s, n - s), "bottom-left": (n - s, 0)}


def check_gallery(path, names):
    img = read_rgb(path)
    w, h, cols = grid_size(len(names), CELL, COLUMNS)
    if not check(img.shape[:2] == (h, w), "gallery.png is %d x %d for %d targets (got %d x %d)"
                 % (w, h, len(names), img.shape[1], img.shape[0])):
        return
    s = INSET + 2 * INSET_PAD
    for k, name in enumerate(names):
        cell = cell_of(img, k, CELL, cols)
        blue, white, gray, coloured = masks(cell)
        # The inset: one corner almost entirely in the field's colours.
        fill = {c: coloured[y:y + s, x:x + s].mean() for c, (y, x) in corner_boxes(CELL).items()}
        corner = max(fill, key=fill.get)
        check(fill[corner] > 0.6, "%s: DriverField inset in the %s corner (%.0f %% coloured)"
              % (name, corner, 100 * fill[corner]))
        y, x = corner_boxes(CELL)[corner]
        outside = np.ones_like(blue)
        outside[y:y + s, x:x + s] = False
        blue, white, gray = blue & outside, white & outside, gray & outside
        check(gray.sum() > 3000, "%s: the light-gray target is drawn (%d px)" % (name, gray.sum()))
        check(blue.sum() > 300, "%s: the blue bubble is drawn (%d px)" % (name, blue.sum()))
        # On the outline: a 3 px line over the gray/white edge has both
        # within a few pixels; a bubble inside the shape (the seed) has gray
        # only, one outside has white only.
        on_edge = blue & near(white, 4) & near(gray, 4)
        frac = on_edge.sum() / float(max(1, blue.sum()))
        check(frac > 0.9, "%s: %.1f %% of the bubble's pixels lie on the gray/white outline"
              % (name, 100 * frac))
        # And the outline is covered: few gray pixels touch white directly.
        bare = gray & near(white, 1)
        check(bare.sum() < 0.1 * blue.sum(), "%s: the outline is under the bubble "
              "(%d gray pixels touch white, %d blue)" % (name, bare.sum(), blue.sum()))


def shape_of(cell):
    """Blue pixels of a frame: bounding-box area and relative spread of the
    distance to their centroid (about 0 for a circle)."""
    blue = masks(cell)[0]
    ys, xs = np.nonzero(blue)
    if len(xs) < 50:
        return None
    r = np.hypot(xs - xs.mean(), ys - ys.mean())
    return {"pixels": len(xs), "bbox": float((xs.max() - xs.min()) * (ys.max() - ys.min())),
            "spread": float(r.std() / r.mean())}


def check_strip(path, flow):
    img = read_rgb(path)
    w, h, cols = grid_size(STRIP_FRAMES, STRIP_CELL, STRIP_FRAMES)
    if not check(img.shape[:2] == (h, w), "strip.png is %d x %d for %d frames (got %d x %d)"
                 % (w, h, STRIP_FRAMES, img.shape[1], img.shape[0])):
        return
    shapes = []
    for k in range(STRIP_FRAMES):
        cell = cell_of(img, k, STRIP_CELL, cols)
        shape = shape_of(cell)
        gray = masks(cell)[2].sum()
        check(shape is not None and gray > 2000, "strip frame %d: blue bubble (%s px) on the "
              "gray target (%d px)" % (k, shape and shape["pixels"], gray))
        shapes.append(shape)
    first, last = shapes[0], shapes[-1]
    if first and last:
        check(first["spread"] < 0.05, "strip: the first frame is a circle (radius spread %.3f)"
              % first["spread"])
        check(last["bbox"] > 1.5 * first["bbox"], "strip: the bubble grows (bounding box %.0f -> %.0f px^2)"
              % (first["bbox"], last["bbox"]))
        if flow == "star":
            check(last["spread"] > 0.15, "strip: the last frame is a star, not a circle "
                  "(radius spread %.3f)" % last["spread"])


def on_outline(cell):
    """(fraction of the blue pixels on the gray/white outline, gray pixels
    touching white directly, blue pixels), as check_gallery judges a cell."""
    blue, white, gray, _ = masks(cell)
    on_edge = blue & near(white, 4) & near(gray, 4)
    bare = gray & near(white, 1)
    n = int(blue.sum())
    return on_edge.sum() / float(max(1, n)), int(bare.sum()), n


def star_orientation(cell):
    """The five-fold orientation of the blue curve, degrees counter-clockwise
    (y up), modulo 72: the phase of the fifth angular harmonic of its pixels'
    distance to their centroid."""
    ys, xs = np.nonzero(masks(cell)[0])
    cx, cy = xs.mean(), ys.mean()
    c = (np.hypot(xs - cx, ys - cy) * np.exp(5j * np.arctan2(-(ys - cy), xs - cx))).sum()
    return math.degrees(np.angle(c)) / 5.0


def blue_centroid(cell):
    ys, xs = np.nonzero(masks(cell)[0])
    return xs.mean(), ys.mean()


def check_motion(path):
    """The moving star: every frame the bubble on the moving target's
    outline, the same shape throughout, shifted up-left and turned 45
    degrees from the first frame to the last."""
    img = read_rgb(path)
    w, h, cols = grid_size(MOTION_FRAMES, STRIP_CELL, MOTION_FRAMES)
    if not check(img.shape[:2] == (h, w), "motion.png is %d x %d for %d frames (got %d x %d)"
                 % (w, h, MOTION_FRAMES, img.shape[1], img.shape[0])):
        return
    cells = [cell_of(img, k, STRIP_CELL, cols) for k in range(MOTION_FRAMES)]
    shapes = []
    for k, cell in enumerate(cells):
        gray = masks(cell)[2].sum()
        frac, bare, n = on_outline(cell)
        check(n > 300 and gray > 2000, "motion frame %d: blue bubble (%d px) on the gray target "
              "(%d px)" % (k, n, gray))
        check(frac > 0.9, "motion frame %d: %.1f %% of the bubble's pixels lie on the moving "
              "target's outline" % (k, 100 * frac))
        check(bare < 0.1 * max(1, n), "motion frame %d: the outline is under the bubble (%d gray "
              "pixels touch white, %d blue)" % (k, bare, n))
        shapes.append(shape_of(cell))
    if None in shapes:
        return
    spreads = [sh["spread"] for sh in shapes]
    check(min(spreads) > 0.15, "motion: every frame is a star, not a circle (radius spread %.3f "
          "... %.3f)" % (min(spreads), max(spreads)))
    check(max(spreads) - min(spreads) < 0.03 and
          max(sh["pixels"] for sh in shapes) < 1.2 * min(sh["pixels"] for sh in shapes),
          "motion: the bubble keeps its shape (radius spread %.3f ... %.3f, %d ... %d px)"
          % (min(spreads), max(spreads), min(sh["pixels"] for sh in shapes),
             max(sh["pixels"] for sh in shapes)))
    (x0, y0), (x1, y1) = blue_centroid(cells[0]), blue_centroid(cells[-1])
    dx, dy = x1 - x0, y1 - y0
    check(abs(dx - MOTION_SHIFT[0]) < 5 and abs(dy - MOTION_SHIFT[1]) < 5,
          "motion: the bubble moved by (%.1f, %.1f) px from the first frame to the last, "
          "expected (%.1f, %.1f): 50 px of the image up-left" % ((dx, dy) + MOTION_SHIFT))
    turn = (star_orientation(cells[-1]) - star_orientation(cells[0])) % 72.0
    check(abs(turn - MOTION_TURN) < 5, "motion: the bubble turned %.1f degrees (expected %g)"
          % (turn, MOTION_TURN))


def series_keyframes(series):
    """Keyframe names of a .series file, one per run of the same file."""
    with open(series) as f:
        names = [os.path.splitext(os.path.basename(e["name"]))[0] for e in json.load(f)["files"]]
    return [n for i, n in enumerate(names) if i == 0 or names[i - 1] != n]


def saturated(cell, tol=12, saturation=40):
    """Pixels of a 3D film cell that are coloured (not the dark background,
    not the gray target, not white), and their hues in degrees."""
    rgb = cell.astype(np.int16)
    bg = rgb[2, 2]
    drawn = np.any(np.abs(rgb - bg) > tol, axis=2)
    mx, mn = rgb.max(axis=2), rgb.min(axis=2)
    sat = drawn & ((mx - mn) > saturation)
    r, g, b = [rgb[..., k][sat].astype(float) for k in range(3)]
    hue = (np.degrees(np.arctan2(np.sqrt(3.0) * (g - b), 2.0 * r - g - b)) + 360.0) % 360.0
    return int(sat.sum()), hue


def check_film3d(path):
    """film3d.png: FILM3D_FRAMES frames of the jack's soap film; the thick
    young film is white, the settled one shows interference colours of
    several hues."""
    img = read_rgb(path)
    n = FILM3D_FRAMES
    w = 2 * MARGIN + n * STRIP_CELL + (n - 1) * GAP
    h = TITLE + MARGIN + STRIP_CELL + LABEL + MARGIN
    if not check(img.shape[:2] == (h, w), "film3d.png is %d x %d for %d frames (got %d x %d)"
                 % (w, h, n, img.shape[1], img.shape[0])):
        return
    cells = [cell_of(img, k, STRIP_CELL, n) for k in range(n)]
    first, _ = saturated(cells[0])
    last, hue = saturated(cells[-1])
    bins = np.histogram(hue, bins=12, range=(0.0, 360.0))[0] if last else np.zeros(12)
    hues = int((bins > 0.03 * max(1, last)).sum())
    print("film3d: coloured px first %d, last %d; hue bins over 3 %%: %d" % (first, last, hues))
    check(last > 3000, "film3d: the settled film is coloured (%d coloured px)" % last)
    check(first < 0.3 * max(1, last), "film3d: the young thick film is white, not coloured (%d "
          "coloured px, %d in the last frame)" % (first, last))
    check(hues >= 3, "film3d: the settled film shows several interference hues (%d of 12 hue bins "
          "hold over 3 %% of its coloured pixels)" % hues)


def gold_of(cell):
    """The Plateau borders' gold tubes ([1.0, 0.78, 0.15], lit): bright,
    orange-yellow pixels; neither the films' tints (blue, gray, tan and red
    at opacity 0.35 on the dark background) nor the background qualify."""
    r, g, b = cell[..., 0], cell[..., 1], cell[..., 2]
    return (r >= 140) & (g >= 0.55 * r) & (g <= 0.9 * r) & (b <= 0.45 * r)


def check_foam3d(path, text):
    """foam3d.png: the seed and the relaxed foam, each a cluster of
    translucent soap films in interference colours (bluish and reddish ones)
    with gold borders, whole in its cell on the dark background; the
    relaxed one differs from the seed, and the run's log (the labels' numbers)
    has its films at 120 degrees within the mesh's resolution."""
    img = read_rgb(path)
    n = FOAM3D_FRAMES
    w = 2 * MARGIN + n * FOAM3D_CELL + (n - 1) * GAP
    h = TITLE + MARGIN + FOAM3D_CELL + LABEL + MARGIN
    if not check(img.shape[:2] == (h, w), "foam3d.png is %d x %d for %d frames (got %d x %d)"
                 % (w, h, n, img.shape[1], img.shape[0])):
        return
    cells = [cell_of(img, k, FOAM3D_CELL, n) for k in range(n)]
    for k, cell in enumerate(cells):
        what = ("the seed", "the relaxed foam")[k]
        bg = np.abs(cell - FOAM3D_BACKGROUND).max(axis=2) <= 12
        check(bg[:3].all() and bg[-3:].all() and bg[:, :3].all() and bg[:, -3:].all(),
              "foam3d frame %d (%s): the dark background all round, the cluster whole in the "
              "frame" % (k, what))
        drawn = 1.0 - bg.mean()
        check(0.15 < drawn < 0.8, "foam3d frame %d (%s): the cluster covers %.0f %% of the frame "
              "(15-80 %%)" % (k, what, 100 * drawn))
        gold = gold_of(cell)
        check(gold.sum() > 800, "foam3d frame %d (%s): gold Plateau borders drawn (%d px)"
              % (k, what, gold.sum()))
        r, b = cell[..., 0], cell[..., 2]
        bluish = ~bg & (b > r + 25)
        reddish = ~bg & (r > b + 25) & ~gold
        # The soap-film preset: interference colours of more than one hue
        # (a white or one-hue film fails).
        check(bluish.sum() > 3000 and reddish.sum() > 3000, "foam3d frame %d (%s): films in "
              "interference colours of several hues (%d bluish, %d reddish px)"
              % (k, what, bluish.sum(), reddish.sum()))
    changed = (np.abs(cells[0] - cells[1]).max(axis=2) > 24).mean()
    check(changed > 0.03, "foam3d: the relaxed foam differs from the seed (%.1f %% of the pixels)"
          % (100 * changed))
    # The labels' angle figures, as the gallery logs them per frame.
    devs = [float(m) for m in re.findall(r"foam3d: t = \S+ .*?\|angle - 120\| ([0-9.]+) deg", text)]
    if check(len(devs) == n, "foam3d: the run logged the films' angles of %d frames (got %d)"
             % (n, len(devs))):
        check(devs[0] > 5.0 and devs[-1] < 3.0, "foam3d: the seed's films meet far from 120 "
              "degrees (%.1f on average), the relaxed foam's at 120 within the mesh's resolution "
              "(%.2f < 3)" % (devs[0], devs[-1]))


def check_word3d(path, text):
    """word3d.png: the seed and the taken word, each the word's bubbles in
    several saturated colours over the dark background, whole in the cell;
    the bubbles grew from the seed (more coloured pixels), and the run's
    log has the taken word's IoU at 0.95 or more."""
    img = read_rgb(path)
    n = FOAM3D_FRAMES
    w = 2 * MARGIN + n * FOAM3D_CELL + (n - 1) * GAP
    h = TITLE + MARGIN + FOAM3D_CELL + LABEL + MARGIN
    if not check(img.shape[:2] == (h, w), "word3d.png is %d x %d for %d frames (got %d x %d)"
                 % (w, h, n, img.shape[1], img.shape[0])):
        return
    coloured = []
    for k in range(n):
        cell = cell_of(img, k, FOAM3D_CELL, n).astype(int)
        bg = np.abs(cell - FOAM3D_BACKGROUND).max(axis=2) <= 12
        sat = (cell.max(axis=2) - cell.min(axis=2)) > 60
        hues = np.unique((cell[sat] // 32).reshape(-1, 3), axis=0, return_counts=True)[1]
        check(bg[:3].all() and bg[-3:].all(), "word3d frame %d: the dark background above and below, "
              "the word whole in the frame" % k)
        check((hues >= 200).sum() >= 6, "word3d frame %d: bubbles in at least six colours (%d)"
              % (k, (hues >= 200).sum()))
        coloured.append(int(sat.sum()))
    check(coloured[1] > 1.05 * coloured[0], "word3d: the bubbles grew from the seed (%d to %d coloured px)"
          % tuple(coloured))
    ious = [float(m) for m in re.findall(r"word3d: t = \S+\s+IoU ([0-9.]+)", text)]
    if check(len(ious) == n, "word3d: the run logged the IoU of %d frames (got %d)" % (n, len(ious))):
        check(ious[-1] >= 0.95, "word3d: the taken word's union IoU %.4f >= 0.95" % ious[-1])


def check_morph(path, series):
    """The morph: the seed inside the first target, each keyframe's settled
    frame with the bubble on that target's outline, the frames between two
    keyframes with the bubble on its way (not on the shown outline)."""
    keys = series_keyframes(series)
    n_frames = 2 * len(keys)
    img = read_rgb(path)
    w, h, cols = grid_size(n_frames, STRIP_CELL, n_frames)
    if not check(img.shape[:2] == (h, w), "morph.png is %d x %d for %d frames (%d keyframes: %s; "
                 "got %d x %d)" % (w, h, n_frames, len(keys), ", ".join(keys), img.shape[1],
                                   img.shape[0])):
        return
    settled = []
    for k in range(n_frames):
        cell = cell_of(img, k, STRIP_CELL, cols)
        gray = masks(cell)[2]
        frac, bare, n = on_outline(cell)
        check(n > 300 and gray.sum() > 2000, "morph frame %d: blue bubble (%d px) on a gray "
              "target (%d px)" % (k, n, gray.sum()))
        shape = shape_of(cell)
        if k == 0:
            check(frac < 0.5 and shape is not None and shape["spread"] < 0.05,
                  "morph frame 0: the seed circle inside the %s, not on its outline (%.1f %% "
                  "on it)" % (keys[0], 100 * frac))
        elif k % 2 == 1:
            name = keys[k // 2]
            check(frac > 0.9 and bare < 0.1 * max(1, n), "morph frame %d (%s, settled): %.1f %% "
                  "of the bubble on the outline, %d gray pixels touch white" % (k, name, 100 * frac,
                                                                               bare))
            if shape is not None and name == "circle":
                check(shape["spread"] < 0.05, "morph frame %d: a circle (radius spread %.3f)"
                      % (k, shape["spread"]))
            if shape is not None and name == "star":
                check(shape["spread"] > 0.15, "morph frame %d: a star (radius spread %.3f)"
                      % (k, shape["spread"]))
            settled.append((name, gray | masks(cell)[0]))
        else:
            check(frac < 0.8, "morph frame %d (%s -> %s): the bubble is on its way, off the shown "
                  "target's outline (%.1f %% on it)" % (k, keys[k // 2 - 1], keys[k // 2], 100 * frac))
    for i in range(len(settled)):
        for j in range(i + 1, len(settled)):
            a, b = settled[i][1], settled[j][1]
            iou = (a & b).sum() / float(max(1, (a | b).sum()))
            check(iou < 0.9, "morph: the %s and the %s frames show different targets (IoU %.2f)"
                  % (settled[i][0], settled[j][0], iou))


def check_gif(path, ffprobe, frames):
    size = os.path.getsize(path)
    check(size < 2 * 1024 * 1024, "flow.gif is %d KB (< 2 MB)" % (size // 1024))
    p = subprocess.run([ffprobe, "-v", "error", "-count_frames", "-select_streams", "v:0",
                        "-show_entries", "stream=codec_name,width,height,nb_read_frames",
                        "-of", "default=noprint_wrappers=1", path],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    info = dict(line.split("=", 1) for line in p.stdout.split() if "=" in line)
    check(p.returncode == 0 and info.get("codec_name") == "gif", "flow.gif is a GIF (%s)"
          % p.stdout.strip().replace("\n", ", "))
    check(info.get("width") == str(GIF_SIZE) and info.get("height") == str(GIF_SIZE),
          "flow.gif is %d x %d" % (GIF_SIZE, GIF_SIZE))
    n = int(info.get("nb_read_frames", "0") or 0)
    check(n > 1 and n >= frames, "flow.gif has %d frames (> 1, at least the %d rendered)" % (n, frames))


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--gallery", required=True, help="the scripts/gallery command")
    ap.add_argument("--out", required=True)
    ap.add_argument("--targets", nargs="+", default=["circle", "letter_L", "star"])
    ap.add_argument("--flow", default="star")
    ap.add_argument("--gif-frames", type=int, default=6)
    ap.add_argument("--ffprobe", default="ffprobe")
    ap.add_argument("--morph-series", default=DEFAULT_SERIES,
                    help="the keyframe series morph.png shows (default %(default)s)")
    args = ap.parse_args(argv)
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)

    cmd = [args.gallery, "--out", out, "--targets"] + args.targets + [
        "--flow", args.flow, "--gif-frames", str(args.gif_frames)]
    rc, text = run(cmd, 480)
    check(rc == 0, "scripts/gallery succeeded (exit status %s)" % rc)
    files = {f: os.path.join(out, f)
             for f in ("gallery.png", "strip.png", "flow.gif", "motion.png", "morph.png",
                       "film3d.png", "foam3d.png", "word3d.png", "word.png", "foam_motion.png")}
    for f, path in files.items():
        there = os.path.isfile(path) and os.path.getsize(path) > 0
        check(there and ("wrote " + path) in text, "%s written and reported" % f)
    for f in ("gallery.png", "strip.png", "motion.png", "morph.png", "film3d.png", "foam3d.png",
              "word3d.png", "word.png", "foam_motion.png"):
        if os.path.isfile(files[f]):
            check(os.path.getsize(files[f]) < 1024 * 1024, "%s is %d KB (< 1 MB)"
                  % (f, os.path.getsize(files[f]) // 1024))
    if os.path.isfile(files["gallery.png"]):
        check_gallery(files["gallery.png"], sorted(args.targets))
    if os.path.isfile(files["strip.png"]):
        check_strip(files["strip.png"], args.flow)
    if os.path.isfile(files["flow.gif"]):
        check_gif(files["flow.gif"], args.ffprobe, args.gif_frames)
    if os.path.isfile(files["motion.png"]):
        check_motion(files["motion.png"])
    if os.path.isfile(files["morph.png"]):
        check_morph(files["morph.png"], args.morph_series)
    if os.path.isfile(files["film3d.png"]):
        check_film3d(files["film3d.png"])
    if os.path.isfile(files["foam3d.png"]):
        check_foam3d(files["foam3d.png"], text)
    if os.path.isfile(files["word3d.png"]):
        check_word3d(files["word3d.png"], text)
    this = sys.modules[__name__]
    if os.path.isfile(files["word.png"]):
        check_gallery_foam.check_word(this, files["word.png"])
    if os.path.isfile(files["foam_motion.png"]):
        check_gallery_foam.check_foam_motion(this, files["foam_motion.png"])

    # --no-motion --no-morph --no-film3d --no-foam3d --no-word3d: the other pictures only
    # (one small target).
    skip_out = out + "-skip"
    shutil.rmtree(skip_out, ignore_errors=True)
    rc, text = run([args.gallery, "--out", skip_out, "--targets", "circle", "--flow", "circle",
                    "--gif-frames", "2", "--no-motion", "--no-morph", "--no-film3d",
                    "--no-foam3d", "--no-word3d", "--no-word", "--no-foam-motion"], 120)
    written = sorted(os.listdir(skip_out)) if os.path.isdir(skip_out) else []
    check(rc == 0 and written == ["flow.gif", "gallery.png", "strip.png"],
          "--no-motion --no-morph --no-film3d --no-foam3d --no-word3d --no-word --no-foam-motion "
          "write gallery.png, strip.png and "
          "flow.gif only (exit status %s, wrote %s)" % (rc, written))

    # Bad input: a clear message, a failing exit status, nothing written.
    bad_out = out + "-bad"
    shutil.rmtree(bad_out, ignore_errors=True)
    rc, text = run([args.gallery, "--out", bad_out, "--targets", "star", "no_such_shape"], 120)
    check(rc not in (0, None) and "no target 'no_such_shape'" in text,
          "a missing target fails with a message naming it (exit status %s)" % rc)
    check(not os.path.exists(bad_out), "a failed run writes nothing")

    print("%d check(s) failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
