"""Bad meshes given to the 3D demo (issue 21), run as README documents it,
from a working directory of its own with the user's environment:

    <source>/scripts/demo --3d broken.stl --out DIR

for random bytes named broken.stl, a binary STL cut short, a binary STL
whose header claims 1894381 triangles in 812 bytes, a PLY whose header
claims 2000000000 vertices, random bytes named .obj and an OBJ face with an
out-of-range index. Before, VTK's binary STL reader aborted pvpython with a
stack trace (exit status 134). Each run must end with exit status 2, one
line "[bubbleflow] error: NAME: ..." saying what is wrong, no VTK error
report, stack trace or core dump, and no output folder. (A good STL through
the same command is Python.DemoModes' egg.stl run.)

A build tree other than <source>/build is passed to the demo as BF_BUILD
(as Testing/Pictures does), so it runs this tree's plugin.
"""
import os
import random
import shutil
import struct
import subprocess
import sys

from demo_run import user_environment  # the user's environment (shared with the other demo tests)

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(SOURCE, "scripts", "demo")
WORK = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "bad_mesh")

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def run_demo(cwd, args, out):
    """scripts/demo ARGS --out OUT in cwd: (exit status, stdout + stderr).
    One retry when Xvfb could not start (concurrent xvfb-run -a calls)."""
    cmd = [DEMO] + args + ["--out", out]
    print("$ cd %s && %s" % (cwd, " ".join(cmd)))
    sys.stdout.flush()
    for attempt in range(2):
        shutil.rmtree(out, ignore_errors=True)
        proc = subprocess.run(cmd, cwd=cwd, env=user_environment(), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=300)
        if proc.returncode != 0 and "Xvfb failed to start" in proc.stdout and attempt == 0:
            print("Xvfb did not start, once more")
            continue
        break
    print(proc.stdout.rstrip()[-3000:])
    return proc.returncode, proc.stdout


# --- the bad files ---------------------------------------------------------
TETRA = [((0, 0, 0), (0, 1, 0), (1, 0, 0)), ((0, 0, 0), (1, 0, 0), (0, 0, 1)),
         ((0, 0, 0), (0, 0, 1), (0, 1, 0)), ((1, 0, 0), (0, 1, 0), (0, 0, 1))]


def binary_stl(count=None):
    data = b"binary STL".ljust(80, b" ") + struct.pack("<I", len(TETRA) if count is None else count)
    for tri in TETRA:
        data += struct.pack("<3f", 0, 0, 0)
        for v in tri:
            data += struct.pack("<3f", *v)
        data += b"\0\0"
    return data


def huge_count_ply():
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
              "property float x\nproperty float y\nproperty float z\nelement face 4\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    return header + bytes(100)


rng = random.Random(21)
CASES = [
    # (file name, bytes, words the message must hold)
    ("broken.stl", bytes(rng.randrange(256) for _ in range(812)),
     ["broken.stl: binary STL header claims", "but the file has 812 bytes", "re-export"]),
    ("truncated.stl", binary_stl()[:200],
     ["truncated.stl: binary STL header claims 4 triangles (284 bytes) but the file has 200 "
      "bytes: the file is truncated"]),
    ("huge_count.stl", (binary_stl(1894381) + bytes(812))[:812],
     ["binary STL header claims 1894381 triangles (94719134 bytes) but the file has 812 bytes"]),
    ("huge_count.ply", huge_count_ply(),
     ["huge_count.ply: the PLY header claims 2000000000 vertices", "truncated"]),
    ("broken.obj", bytes(rng.randrange(256) for _ in range(812)),
     ["broken.obj:", "not text", "re-export"]),
    ("out_of_range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
     ["out_of_range.obj: line 4 refers to vertex 9 but the file has only 3"]),
]

cwd = os.path.join(WORK, "cwd")
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(cwd)
for name, data, words in CASES:
    with open(os.path.join(cwd, name), "wb") as f:
        f.write(data)
    out = os.path.join(WORK, "out_" + name.replace(".", "_"))
    rc, text = run_demo(cwd, ["--3d", name], out)
    label = "--3d %s" % name
    check(rc == 2, "%s: exit status 2 (got %d; 134 is the old abort)" % (label, rc))
    errors = [ln for ln in text.splitlines() if "[bubbleflow] error:" in ln]
    check(len(errors) == 1, "%s: one '[bubbleflow] error:' line (got %d)" % (label, len(errors)))
    line = errors[0] if errors else ""
    for w in words:
        check(w in line, "%s: the message says '%s'" % (label, w))
    for bad in ("Stack trace", "Loguru caught a signal", "SIGABRT", "ERR|", "Traceback",
                "core dumped", "bad_alloc"):
        check(bad not in text, "%s: no '%s' in the output" % (label, bad))
    cores = [f for f in os.listdir(cwd) if f == "core" or f.startswith("core.")]
    check(not cores, "%s: no core dump in the working directory (%s)" % (label, cores))
    check(not os.path.exists(out), "%s: nothing written into --out" % label)

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all bad mesh checks passed")
