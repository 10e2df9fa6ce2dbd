"""GUI.<state>.<way>: one documented way into the ParaView GUI, taken as a
user takes it, judged on what the user sees.

    pvpython run_documented_command.py --way state|script|load-state
        --example Data/Examples/NAME.py --paraview PARAVIEW --out DIR
        --baseline PNG --threshold T

Run under xvfb-run. The ways (README.md, Data/Examples/README.md):
  state       paraview --state=RELATIVE/PATH/NAME.py
  script      paraview --script=RELATIVE/PATH/NAME.py
  load-state  paraview, then File > Load State... and the file's path typed
              into ParaView's file dialog, Enter
Each starts from a working directory that is not the repository (the state
path is given relative to it), with the caller's environment minus every
BUBBLEFLOW_* variable (the plugin comes from PV_PLUGIN_PATH alone) and a
fresh HOME, so ParaView starts as on a first run. The test then works the
GUI through the X server only (xgui.py): it closes the Welcome dialog,
waits for the first frame, presses the VCR Play button, watches the frames
go by, presses Last Frame, and quits with Ctrl+Q.

What is judged in the render view depends on what the state shows, which
it declares in a line "# GUI check: KIND" (default outline):
  outline  one bubble curve in the bubble colour taking a 2D target;
  foam     films coloured by bubble (any saturated colour) taking a target;
  surface  a 3D bubble seen against a plain background, relaxing to a sphere;
  surface-target  a coloured 3D bubble growing inside a translucent gray 3D
           target until it fills the target's projection;
  surface-motion  as surface-target, the target volume moved and turned by
           Target Motion: the bubble fills the moved target's projection;
  foam3d   a translucent 3D foam with its Plateau borders as gold tubes,
           its walls growing as the films turn to 120 degrees;
  foam3d-target  connected 3D bubbles, each in its own colour, growing
           inside a translucent gray 3D target until they fill it.

It passes only if
  - the first frame shows the bubble (outline: a curve inside the target,
    the seed, not yet on the outline; foam: films not yet covering the
    outline; surface: a silhouette that is not round; surface-target: a
    bubble filling less than half of the target's projection; foam3d: the
    films and their borders; foam3d-target: the target and bubbles of at
    least six colours, not yet filling its projection);
  - Play changes the picture several times and ends on the same picture as
    Last Frame (the animation ran to the last time step);
  - on the last frame the bubble has taken the shape (outline: the curve
    lies on the target's outline, xgui.curve_on_outline; foam: the films
    cover the outline and stay inside the target, xgui.foam_on_outline;
    surface: the silhouette is round, xgui.silhouette; surface-target: the
    bubble fills the target's projection and stays inside the projection
    seen at the first frame, xgui.bubble_in_target; foam3d: the borders
    longer on screen than at the first frame, xgui.foam3d; foam3d-target:
    the bubbles grew, fill the target's projection and stay inside the
    projection seen at the first frame, xgui.bubble_in_target) and the render view
    matches the baseline (vtkTesting, explicit threshold, PASSED);
  - ParaView quits with status 0 (no crash, no hang).
Pictures of every stage are left in DIR.
"""
import argparse
import hashlib
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import xgui  # noqa: E402

check = xgui.check


def state_kind(example):
    """The "# GUI check: KIND" line of a state (outline if none)."""
    with open(example) as f:
        for line in f:
            if line.startswith("# GUI check:"):
                kind = line.split(":", 1)[1].strip()
                if kind not in JUDGES:
                    raise SystemExit("%s: unknown GUI check '%s'" % (example, kind))
                return kind
    return "outline"


def seen_outline(view):
    return view is not None and xgui.curve_on_outline(view)["bubble_px"] > 200


def first_outline(view):
    m = xgui.curve_on_outline(view)
    print("first frame:", m, "view %dx%d" % (view.shape[1], view.shape[0]))
    check(m["bubble_px"] > 200, "first frame: the bubble colour is present (%d px)" % m["bubble_px"])
    check(m["on_outline"] < 0.5 and m["outline_covered"] < 0.3,
          "first frame: the curve is the seed, not yet on the outline (%.0f %% of it on the "
          "outline, %.0f %% of the outline covered)" % (100 * m["on_outline"],
                                                       100 * m["outline_covered"]))


def last_outline(view):
    m = xgui.curve_on_outline(view)
    print("last frame:", m)
    check(m["on_outline"] > 0.9, "last frame: the curve lies on the target's outline "
          "(%.1f %% of its pixels)" % (100 * m["on_outline"]))
    check(m["outline_covered"] > 0.95, "last frame: the curve covers the outline (%.1f %%)"
          % (100 * m["outline_covered"]))


def seen_foam(view):
    return view is not None and xgui.foam_on_outline(view)["film_px"] > 200


def first_foam(view):
    m = xgui.foam_on_outline(view)
    print("first frame:", m)
    check(m["film_px"] > 200, "first frame: the films are drawn (%d px)" % m["film_px"])
    check(m["outline_covered"] < 0.5, "first frame: the seed foam does not yet cover the outline "
          "(%.0f %%)" % (100 * m["outline_covered"]))


def last_foam(view):
    m = xgui.foam_on_outline(view)
    print("last frame:", m)
    check(m["outline_covered"] > 0.95, "last frame: the foam's outer films cover the target's "
          "outline (%.1f %%)" % (100 * m["outline_covered"]))
    check(m["outside_fraction"] < 0.05, "last frame: the films stay inside the target (%.1f %% "
          "outside)" % (100 * m["outside_fraction"]))


def seen_surface(view):
    return view is not None and xgui.silhouette(view)["px"] > 2000


def first_surface(view):
    m = xgui.silhouette(view)
    print("first frame:", m)
    check(m["px"] > 2000, "first frame: the 3D bubble is drawn (%d px)" % m["px"])
    check(abs(m["aspect"] - 1.0) > 0.12, "first frame: the bubble is not round yet (aspect %.3f)"
          % m["aspect"])


def last_surface(view):
    m = xgui.silhouette(view)
    print("last frame:", m)
    check(abs(m["aspect"] - 1.0) < 0.04 and m["fill"] > 0.95,
          "last frame: the bubble has relaxed to a sphere (aspect %.3f, disk fill %.3f)"
          % (m["aspect"], m["fill"]))


# The target's projection at the first frame (the seed is well inside it):
# the last frame's bubble must fill it without spilling over.
_first_projection = {}


def seen_surface_target(view):
    return view is not None and xgui.bubble_in_target(view)["bubble_px"] > 500


def first_surface_target(view):
    m = xgui.bubble_in_target(view)
    _first_projection["shape"] = m.pop("shape")
    print("first frame:", m)
    check(m["shape_px"] > 20000, "first frame: the target is drawn (%d px)" % m["shape_px"])
    check(m["bubble_px"] > 500 and m["fill"] < 0.5, "first frame: the bubble is drawn (%d px) and "
          "fills less than half of the target's projection (%.1f %%)"
          % (m["bubble_px"], 100 * m["fill"]))


def last_surface_target(view):
    m = xgui.bubble_in_target(view)
    shape, first = m.pop("shape"), _first_projection.get("shape")
    same = first is not None and first.shape == shape.shape
    overlap = float((first & shape).sum()) / max(1, int((first | shape).sum())) if same else 0.0
    print("last frame:", m, "projection IoU with the first frame %.4f" % overlap)
    check(m["fill"] > 0.93, "last frame: the bubble fills the target's projection (%.1f %%)"
          % (100 * m["fill"]))
    check(overlap > 0.97, "last frame: the picture's shape is still the target's projection "
          "(IoU %.4f with the first frame's: the bubble does not spill over)" % overlap)


def last_surface_motion(view):
    m = xgui.bubble_in_target(view)
    shape, first = m.pop("shape"), _first_projection.get("shape")
    same = first is not None and first.shape == shape.shape
    overlap = float((first & shape).sum()) / max(1, int((first | shape).sum())) if same else 1.0
    print("last frame:", m, "projection IoU with the first frame %.4f" % overlap)
    check(m["fill"] > 0.93, "last frame: the bubble fills the moved target's projection (%.1f %%)"
          % (100 * m["fill"]))
    check(overlap < 0.95, "last frame: the target has moved and the bubble with it (projection IoU "
          "%.4f with the first frame's, < 0.95)" % overlap)


# The 3D foam: its borders' length on screen at the first frame (the walls
# are small); at the last frame the walls have grown toward Plateau's
# angles and their borders with them.
_first_foam3d = {}


def seen_foam3d(view):
    return view is not None and xgui.foam3d(view)["border_px"] > 300


def first_foam3d(view):
    m = xgui.foam3d(view)
    _first_foam3d.update(m)
    print("first frame:", m)
    check(m["px"] > 20000, "first frame: the films are drawn (%d px)" % m["px"])
    check(m["border_px"] > 300, "first frame: the Plateau borders are drawn (%d gold px)" % m["border_px"])


def last_foam3d(view):
    m = xgui.foam3d(view)
    print("last frame:", m)
    first = _first_foam3d.get("border_px", 0)
    check(m["border_px"] > 1.1 * first, "last frame: the walls grew, their borders with them (%d gold px, "
          "%d at the first frame)" % (m["border_px"], first))
    check(m["px"] > 20000, "last frame: the films are drawn (%d px)" % m["px"])


# Connected 3D bubbles in a target: they start at 0.9 of its size (most of
# its projection already) and grow until they fill it. A bubble pixel is
# one whose channels spread by more than FOAM3D_SATURATION (the gray target
# and the dark background spread by a few; measured on the torus state, the
# bubbles' shaded and highlighted pixels by 25 or more: 77 % of the
# projection at the first frame, 96.5 % at the last).
FOAM3D_SATURATION = 25


def first_foam3d_target(view):
    m = xgui.bubble_in_target(view, saturation=FOAM3D_SATURATION)
    _first_projection["shape"] = m.pop("shape")
    _first_projection["bubble_px"] = m["bubble_px"]
    print("first frame:", m, "colours", xgui.colour_count(view))
    check(m["shape_px"] > 20000, "first frame: the target is drawn (%d px)" % m["shape_px"])
    check(m["bubble_px"] > 2000 and m["fill"] < 0.93, "first frame: the bubbles are drawn (%d px) and "
          "do not fill the target's projection yet (%.1f %%)" % (m["bubble_px"], 100 * m["fill"]))
    check(xgui.colour_count(view) >= 6, "first frame: the bubbles show in at least six colours (%d)"
          % xgui.colour_count(view))


def last_foam3d_target(view):
    m = xgui.bubble_in_target(view, saturation=FOAM3D_SATURATION)
    shape, first = m.pop("shape"), _first_projection.get("shape")
    same = first is not None and first.shape == shape.shape
    overlap = float((first & shape).sum()) / max(1, int((first | shape).sum())) if same else 0.0
    grown = _first_projection.get("bubble_px", 0)
    print("last frame:", m, "projection IoU with the first frame %.4f" % overlap)
    check(m["bubble_px"] > 1.03 * grown, "last frame: the bubbles grew (%d px, %d at the first frame)"
          % (m["bubble_px"], grown))
    check(m["fill"] > 0.93, "last frame: the bubbles fill the target's projection (%.1f %%)"
          % (100 * m["fill"]))
    check(overlap > 0.97, "last frame: the picture's shape is still the target's projection "
          "(IoU %.4f with the first frame's: no bubble spills over)" % overlap)


# kind -> (the bubble is in view, first-frame checks, last-frame checks)
JUDGES = {
    "outline": (seen_outline, first_outline, last_outline),
    "foam": (seen_foam, first_foam, last_foam),
    "surface": (seen_surface, first_surface, last_surface),
    "surface-target": (seen_surface_target, first_surface_target, last_surface_target),
    "surface-motion": (seen_surface_target, first_surface_target, last_surface_motion),
    "foam3d": (seen_foam3d, first_foam3d, last_foam3d),
    "foam3d-target": (seen_surface_target, first_foam3d_target, last_foam3d_target),
}


def start(args, out):
    example = os.path.abspath(args.example)
    cwd = os.path.join(out, "cwd")
    os.makedirs(cwd)
    rel = os.path.relpath(example, cwd)
    cmd = [args.paraview]
    if args.way == "state":
        cmd.append("--state=" + rel)
    elif args.way == "script":
        cmd.append("--script=" + rel)
    return xgui.start_paraview(cmd, cwd, out), example


def load_state_from_menu(gui, example):
    """File > Load State... (Alt+F, then L: the item's mnemonic), the path
    typed into the file dialog, Enter."""
    # Without a window manager the main window has the keyboard only once
    # it has been clicked: a click in the (still empty) render view, which
    # does nothing else there.
    box = xgui.render_view_box(xgui.capture(gui.main))
    if box is None:
        box = (0, 0, gui.main.width, gui.main.height)
    xgui.click(gui.main, (box[0] + box[2]) // 2, (box[1] + box[3]) // 2)
    time.sleep(0.3)
    xgui.key("alt+f")
    time.sleep(0.6)
    xgui.key("l")
    dlg = xgui.wait_for("the Load State File dialog", lambda: xgui.find_window("Load State File"), 15)
    if not check(dlg is not None, "File > Load State... opened the 'Load State File' dialog"):
        return False
    time.sleep(0.5)
    xgui.type_text(example)
    time.sleep(0.3)
    xgui.key("Return")
    closed = xgui.wait_for("the dialog to close", lambda: xgui.find_window("Load State File") is None, 15)
    return check(bool(closed), "the file dialog took the path and closed")


def drive(args, out):
    proc, example = start(args, out)
    gui = xgui.Gui(proc, out)
    try:
        if not check(gui.open_main_window() is not None, "the ParaView main window opened"):
            return
        print("main window:", gui.main)
        if not check(gui.dismiss_welcome(), "the Welcome dialog was closed with Escape"):
            return
        if args.way == "load-state":
            time.sleep(1.0)
            if not load_state_from_menu(gui, example):
                return

        # The first frame: the seed.
        seen, judge_first, judge_last = JUDGES[state_kind(example)]
        first = xgui.wait_for("the bubble in the render view",
                              lambda: (lambda fv: fv if seen(fv[1]) else None)(gui.view()), 120)
        if not check(first is not None, "the render view shows the bubble"):
            if gui.alive():
                gui.save(xgui.capture(gui.main), "window_no_bubble")
            return
        full, view, _ = gui.settle(1.5, 60)
        gui.save(full, "window_first_frame")
        gui.save(view, "view_first_frame")
        judge_first(view)

        buttons = xgui.vcr_buttons(full)
        if not check(buttons is not None, "found the VCR buttons in the tool bar"):
            return
        print("VCR buttons:", buttons)

        # Play, and watch. While it plays ParaView shows Pause in place of
        # Play; the animation has ended when the Play icon is back (frames
        # that look alike, a settled foam computed slowly, cannot be taken
        # for the end), and the view has then stayed still.
        px, py = buttons["play"]
        icon = lambda rgb: rgb[py - 8:py + 9, px - 8:px + 9].copy()
        play_icon = icon(full)
        xgui.click(gui.main, px, py)
        # The pointer off the tool bar: a hovered button is drawn highlighted.
        xgui.move(gui.main, gui.main.width // 3, gui.main.height - 8)
        # (A short animation may be over before the first look: the checks
        # below then judge the picture it ended on.)
        playing = xgui.wait_for("Play to start (the Pause icon)",
                                lambda: not (icon(xgui.capture(gui.main)) == play_icon).all(), 10)
        print("Play %s" % ("started: the Play button shows Pause" if playing else "not seen playing"))
        seen = set()

        def ended():
            full_now, view_now = gui.view()
            if view_now is not None:
                seen.add(hashlib.sha1(view_now.tobytes()).hexdigest())
            return (icon(full_now) == play_icon).all()
        xgui.wait_for("Play to end (the Play icon back)", ended, 300, interval=0.5)
        played_full, played, distinct = gui.settle(2.0, 60)
        distinct = max(distinct, len(seen))
        gui.save(played_full, "window_after_play")
        check(distinct >= 4, "Play animated the bubble (%d distinct pictures seen)" % distinct)

        # Last Frame: the converged bubble.
        xgui.click(gui.main, *buttons["last"])
        full, view, _ = gui.settle(2.0, 120)
        gui.save(full, "window_last_frame")
        gui.save(view, "view_last_frame")
        check(played is not None and view is not None and played.shape == view.shape
              and (played == view).all(), "Play ended on the last frame (same picture as Last Frame)")
        judge_last(view)
        check(xgui.compare_with_baseline(view, args.baseline, out, args.threshold,
                                         os.path.splitext(os.path.basename(args.baseline))[0]),
              "last frame matches %s" % args.baseline)

        # Quit as a user does.
        rc = gui.quit()
        check(rc == 0, "Ctrl+Q quit ParaView with status 0 (got %s)" % rc)
    finally:
        gui.kill()
        print("paraview's output: %s" % os.path.join(out, "paraview.log"))


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--way", required=True, choices=("state", "script", "load-state"))
    ap.add_argument("--example", required=True)
    ap.add_argument("--paraview", required=True)
    ap.add_argument("--out", required=True, help="scratch folder (emptied first)")
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--threshold", type=float, required=True)
    return xgui.run_checked(drive, ap.parse_args(argv))


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    os._exit(rc)
