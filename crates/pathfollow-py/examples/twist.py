"""Each method's twist against rmf along the assignment's spiral, plotted and saved.

    python crates/pathfollow-py/examples/twist.py [OUT.png]

The twist is the roll about the nose that takes rmf's frame to the method's (positive
right-handed about the nose), in degrees, unwrapped, against the arc length. rmf turns least about
the tangent, so a method's twist is what it adds: Frenet's follows the spiral's torsion
(more than a turn and a half the other way), axis-angle's, world-up's and banked's the
world's up (about a turn); a flip would show as a jump.
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

import pathfollow

out = sys.argv[1] if len(sys.argv) > 1 else "twist.png"
path = pathfollow.Path.spiral()
u = path.parameters(per_segment=200)
s = path.s_of_u(u)
rmf = path.orient(u, "rmf").matrices
colours = {"axis-angle": "#e0524a", "frenet": "#e8ac1a", "world-up": "#4a7fe0", "banked": "#a852d6"}

fig, ax = plt.subplots(figsize=(9, 4.5), dpi=120)
for method, colour in colours.items():
    frames = path.orient(u, method).matrices
    nose, up, up_rmf = frames[..., 2], frames[..., 1], rmf[..., 1]
    roll = np.arctan2(np.einsum("ij,ij->i", np.cross(up_rmf, up), nose),
                      np.einsum("ij,ij->i", up_rmf, up))
    # unwrapped: a turn past 180 degrees goes on rather than jumping to -180 (a real flip
    # stays a jump)
    twist = np.degrees(np.unwrap(roll))
    ax.plot(s, twist, color=colour, label=method, linewidth=1.6)
ax.axhline(0, color="#4caf50", linewidth=1.2, label="rmf")
ax.set_xlabel("arc length s (path units)")
ax.set_ylabel("twist against rmf (degrees)")
ax.yaxis.set_major_locator(matplotlib.ticker.MultipleLocator(90))
ax.set_title("The assignment's spiral: each method's roll about the nose against rmf")
ax.grid(True, alpha=0.3)
ax.legend(loc="lower left", ncol=5, fontsize=9)
fig.tight_layout()
fig.savefig(out)
print(out)
