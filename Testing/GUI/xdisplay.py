"""wait_for_display(): the X display in $DISPLAY accepts a connection.

VTK aborts the whole process ("bad X server connection", SIGABRT) when the
first render window cannot open the display, so the GUI tests check it
first and wait briefly for a just-started Xvfb instead of crashing."""
import ctypes
import ctypes.util
import os
import sys
import time


def wait_for_display(seconds=20.0):
    name = os.environ.get("DISPLAY")
    if not name:
        print("FAIL: DISPLAY is not set; run under xvfb-run")
        return False
    x11 = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11") or "libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    start = time.time()
    tries = 0
    while True:
        tries += 1
        d = x11.XOpenDisplay(None)
        if d:
            x11.XCloseDisplay(d)
            if tries > 1:
                print("note: display %s answered after %d tries (%.1f s)" % (name, tries, time.time() - start))
            return True
        if time.time() - start > seconds:
            print("FAIL: cannot connect to X display %s for %.0f s (XAUTHORITY=%s)"
                  % (name, seconds, os.environ.get("XAUTHORITY")))
            sys.stdout.flush()
            return False
        time.sleep(0.5)
