"""Pictures.Gallery's checks of the 2D foam pictures (scripts/gallery_foam.py):
word.png, the word BOB with its counters open, and foam_motion.png, a foam
on the moving star. check_gallery.py calls them with itself as `cg` (its
layout helpers and its check, so the failures are counted there)."""
import numpy as np
from scipy import ndimage

WORD_CELL, WORD_FRAMES, WORD_COUNTERS = 400, 2, 5  # B, O, B: 2 + 1 + 2 holes
FOAM_MOTION_BUBBLES = 6
# bubbleflow_pipeline.BUBBLE_PALETTE's first colours (the bubbles' look), 0-255.
PALETTE = np.array([(227, 26, 28), (51, 161, 43), (255, 128, 0), (153, 51, 191),
                    (0, 153, 153), (217, 26, 153)])


def films_of(cell):
    """The films: saturated pixels (each bubble its own palette colour)."""
    return (cell.max(axis=2) - cell.min(axis=2)) > 80


def counters_of(cg, cell):
    """The target's holes seen in a cell: the parts of its white that do not
    reach the cell's border, at least 100 px each (a hole crossed by films
    falls into pieces, or into pieces below 100 px)."""
    white = cg.masks(cell)[1]
    labels, n = ndimage.label(white)
    border = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    keep = [k for k in range(1, n + 1) if k not in border and (labels == k).sum() >= 100]
    return [labels == k for k in keep]


def check_word(cg, path):
    """At the last frame the films lie on the target (inside it or on its
    outline) and all five counters are open, each one white part with films
    along its whole outline; the seed's films lay across them."""
    img = cg.read_rgb(path)
    w, h, cols = cg.grid_size(WORD_FRAMES, WORD_CELL, WORD_FRAMES)
    if not cg.check(img.shape[:2] == (h, w), "word.png is %d x %d for %d frames (got %d x %d)"
                    % (w, h, WORD_FRAMES, img.shape[1], img.shape[0])):
        return
    seed, taken = (cg.cell_of(img, k, WORD_CELL, cols) for k in range(WORD_FRAMES))
    counters = counters_of(cg, taken)
    if not cg.check(len(counters) == WORD_COUNTERS, "word: %d counters seen at the last frame "
                    "(expected %d: B, O, B)" % (len(counters), WORD_COUNTERS)):
        return
    films, gray = films_of(taken), cg.masks(taken)[2]
    n = int(films.sum())
    on = float((films & cg.near(gray, 3)).sum()) / max(1, n)
    cg.check(n > 2000 and on > 0.92, "word: the last frame's films (%d px) lie on the letters "
             "(%.1f %% within 3 px of the gray target)" % (n, 100 * on))
    seed_films = films_of(seed)
    for k, c in enumerate(counters):
        # where the counter is open at the last frame, the seed's films crossed
        before = float((seed_films & c).sum()) / max(1, int(c.sum()))
        rim = c & cg.near(~c, 1)
        covered = float((rim & cg.near(films, 3)).sum()) / max(1, int(rim.sum()))
        cg.check(before > 0.02 and covered > 0.95,
                 "word counter %d (%d px): open at the last frame, its outline %.0f %% under "
                 "films; the seed's films lay on %.1f %% of it" % (k, c.sum(), 100 * covered,
                                                                  100 * before))


def check_foam_motion(cg, path):
    """Every frame a foam (several bubble colours) on the moving star's
    outline, walls inside; the foam moved with the star from first to last."""
    img = cg.read_rgb(path)
    w, h, cols = cg.grid_size(cg.MOTION_FRAMES, cg.STRIP_CELL, cg.MOTION_FRAMES)
    if not cg.check(img.shape[:2] == (h, w), "foam_motion.png is %d x %d for %d frames (got %d x %d)"
                    % (w, h, cg.MOTION_FRAMES, img.shape[1], img.shape[0])):
        return
    centres = []
    for k in range(cg.MOTION_FRAMES):
        cell = cg.cell_of(img, k, cg.STRIP_CELL, cols)
        films = films_of(cell)
        _, white, gray, _ = cg.masks(cell)
        n = int(films.sum())
        on = float((films & cg.near(gray, 3)).sum()) / max(1, n)
        outline = gray & cg.near(white, 1)  # gray touching white: outline not under a film
        colours = sum(int((np.abs(cell - c).max(axis=2) <= 30).sum() > 30) for c in PALETTE)
        cg.check(n > 500 and gray.sum() > 2000 and on > 0.95,
                 "foam motion frame %d: films (%d px) on the gray star (%.1f %% within 3 px)"
                 % (k, n, 100 * on))
        cg.check(outline.sum() < 0.1 * max(1, n), "foam motion frame %d: the star's outline is "
                 "under the films (%d gray pixels touch white, %d film)" % (k, outline.sum(), n))
        # an inner bubble's walls are all shared, drawn under its neighbours'
        cg.check(colours >= FOAM_MOTION_BUBBLES - 2, "foam motion frame %d: a foam, %d of the "
                 "bubbles' %d colours seen" % (k, colours, FOAM_MOTION_BUBBLES))
        ys, xs = np.nonzero(films)
        centres.append((xs.mean(), ys.mean()) if n else (0.0, 0.0))
    dx, dy = centres[-1][0] - centres[0][0], centres[-1][1] - centres[0][1]
    cg.check(abs(dx - cg.MOTION_SHIFT[0]) < 5 and abs(dy - cg.MOTION_SHIFT[1]) < 5,
             "foam motion: the films moved by (%.1f, %.1f) px from the first frame to the last, "
             "expected (%.1f, %.1f)" % ((dx, dy) + cg.MOTION_SHIFT))
