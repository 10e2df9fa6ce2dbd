"""Runs INSIDE the ParaView GUI (paraview --script=this_file), started by
run_gui_test.py. It never decides the test's outcome by itself: it writes a
status file that the driver checks, together with paraview's exit status and
the screenshot comparison.

Environment (set by the driver):
  BUBBLEFLOW_GUI_STATE   the state file to load (Data/Examples/bubbleflow_star.py)
  BUBBLEFLOW_GUI_OUT     folder for status.json and the screenshot
  BUBBLEFLOW_GUI_SIZE    screenshot size in pixels (square)

Steps: (1) the plugin's proxies must already be there, loaded by ParaView
from PV_PLUGIN_PATH (checked before the state runs, since the state would
otherwise load the plugin itself); (2) run the state the way File > Load
State runs a Python state (with __file__ set to the state's path); (3) go to
the last time step with the animation scene; (4) save a screenshot.
"""
import json
import os
import sys
import traceback

from paraview import servermanager, simple

PROXIES = (("sources", "TargetImageReader"), ("filters", "ImageToDriverField"),
           ("sources", "BubbleSeed"), ("filters", "BubbleFlow"),
           ("filters", "BubbleShapeMetrics"))
MENU_CATEGORY = "BubbleFlow"
# Proxies whose XML asks for the BubbleFlow menu category (the reader is
# reached through File > Open instead).
IN_MENU = ("ImageToDriverField", "BubbleSeed", "BubbleFlow", "BubbleShapeMetrics")

out = os.environ["BUBBLEFLOW_GUI_OUT"]
state = os.environ["BUBBLEFLOW_GUI_STATE"]
size = int(os.environ.get("BUBBLEFLOW_GUI_SIZE", "512"))
status = {"errors": [], "checks": []}


def check(cond, what):
    (status["checks"] if cond else status["errors"]).append(what)
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()


def menu_category(group, name):
    """The ShowInMenu category of a proxy definition, or None."""
    pdm = servermanager.ProxyManager().SMProxyManager.GetProxyDefinitionManager()
    xml = pdm.GetProxyDefinition(group, name)
    if xml is None:
        return None
    for i in range(xml.GetNumberOfNestedElements()):
        hints = xml.GetNestedElement(i)
        if hints.GetName() != "Hints":
            continue
        for j in range(hints.GetNumberOfNestedElements()):
            e = hints.GetNestedElement(j)
            if e.GetName() == "ShowInMenu":
                return e.GetAttribute("category")
    return None


def plugin_loaded():
    from paraview.modules.vtkRemotingCore import vtkPVPluginTracker
    tracker = vtkPVPluginTracker.GetInstance()
    for i in range(tracker.GetNumberOfPlugins()):
        if tracker.GetPluginName(i) == "BubbleFlow":
            return bool(tracker.GetPluginLoaded(i)), tracker.GetPluginFileName(i)
    return False, None


try:
    exe = os.path.basename(os.path.realpath("/proc/self/exe"))
    check(exe == "paraview", "running inside the ParaView GUI (process %s)" % exe)

    # (1) The plugin, loaded by ParaView itself from PV_PLUGIN_PATH.
    loaded, where = plugin_loaded()
    check(loaded, "plugin BubbleFlow loaded at startup (from %s)" % where)
    pxm = servermanager.ProxyManager().SMProxyManager
    for group, name in PROXIES:
        check(hasattr(simple, name), "paraview.simple.%s exists" % name)
        check(pxm.GetProxyDefinitionManager().HasDefinition(group, name),
              "proxy definition %s/%s registered" % (group, name))
    for name in IN_MENU:
        group = dict((n, g) for g, n in PROXIES)[name]
        cat = menu_category(group, name)
        check(cat == MENU_CATEGORY, "%s is in the '%s' menu category (got %r)" % (name, MENU_CATEGORY, cat))

    if not status["errors"]:
        # (2) Load the state as File > Load State does for a .py state.
        ns = {"__file__": state, "__name__": "__main__"}
        with open(state) as f:
            exec(compile(f.read(), state, "exec"), ns)
        flow = simple.FindSource("BubbleFlow1")
        reader = simple.FindSource("star.png")
        check(flow is not None and reader is not None, "state created star.png and BubbleFlow1")
        times = list(flow.TimestepValues)
        check(len(times) > 1, "Bubble Flow is temporal (%d time steps)" % len(times))
        scene = simple.GetAnimationScene()
        check(scene.PlayMode == "Snap To TimeSteps", "animation PlayMode is Snap To TimeSteps (got %s)"
              % scene.PlayMode)

        # (3) The last frame, as the VCR toolbar's Last Frame button does.
        scene.GoToLast()
        view = simple.GetActiveView()
        check(abs(view.ViewTime - times[-1]) < 1e-9, "view time %g is the last time step %g"
              % (view.ViewTime, times[-1]))
        poly = servermanager.Fetch(flow)
        st = poly.GetFieldData().GetArray("SimulationTime")
        check(poly.GetNumberOfLines() == 1 and st is not None and abs(st.GetValue(0) - times[-1]) < 1e-9,
              "the flow produced the final frame (one bubble at t = %g)" % times[-1])
        status["final_time"] = times[-1]
        status["frames"] = len(times)

        # (4) The screenshot.
        simple.Render(view)
        shot = os.path.join(out, "gui_last_frame.png")
        simple.SaveScreenshot(shot, view, ImageResolution=[size, size])
        check(os.path.isfile(shot), "screenshot written to %s" % shot)
        status["screenshot"] = shot
except Exception:
    status["errors"].append("exception: " + traceback.format_exc())
    traceback.print_exc()

status["ok"] = not status["errors"]
with open(os.path.join(out, "status.json"), "w") as f:
    json.dump(status, f, indent=2)
print("BUBBLEFLOW_GUI_SCRIPT_DONE ok=%s" % status["ok"])
sys.stdout.flush()
