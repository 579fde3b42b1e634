"""Plots people would rather look at than read (matplotlib, no display needed)."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sorts.maps import cost_map, reference_paths  # noqa: E402
from sorts.traffic import track_labels  # noqa: E402


# One colour per runway's pattern, so that 08's and 26's legs can be told apart.
PATTERN_COLOURS = ("orange", "tab:purple", "tab:brown", "tab:olive")


def _save(fig, path, dpi=100):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _draw_airport(ax, airport):
    for i, rwy in enumerate(airport.runways):
        colour = PATTERN_COLOURS[i % len(PATTERN_COLOURS)]
        end = rwy.departure_end()
        ax.plot([rwy.threshold[0] / 1e3, end[0] / 1e3], [rwy.threshold[1] / 1e3, end[1] / 1e3],
                color="k", lw=4, solid_capstyle="butt")
        label = rwy.threshold - 400.0 * rwy.direction()
        ax.text(label[0] / 1e3, label[1] / 1e3, rwy.name, ha="center", va="center", fontsize=9)
        legs = airport.pattern_legs(i)
        pts = np.array([legs.entry_start, legs.downwind_entry, legs.base_start, legs.final_start,
                        legs.threshold]) / 1e3
        ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=1.2, label="pattern %s" % rwy.name)
        up = np.array([end, legs.crosswind_end, legs.downwind_entry]) / 1e3
        ax.plot(up[:, 0], up[:, 1], color=colour, lw=1.2, ls=":")
        g = airport.goal
        d, n = rwy.direction(), np.array([-rwy.direction()[1], rwy.direction()[0]])
        corners = [rwy.threshold - a * d + c * n for a, c in
                   ((g.along_min, -g.cross_max), (g.along_max, -g.cross_max), (g.along_max, g.cross_max),
                    (g.along_min, g.cross_max), (g.along_min, -g.cross_max))]
        corners = np.array(corners) / 1e3
        ax.fill(corners[:, 0], corners[:, 1], color="green", alpha=0.4)
    t = np.linspace(0, 2 * np.pi, 361)
    c = airport.reference_point / 1e3
    for radius, color, name in ((airport.spawn_ring_radius, "tab:cyan", "spawn ring"),
                                (airport.boundary_radius, "tab:red", "boundary")):
        ax.plot(c[0] + radius / 1e3 * np.cos(t), c[1] + radius / 1e3 * np.sin(t), color=color, lw=1,
                label="%s %.0f km" % (name, radius / 1e3))


def plot_airport(airport, library, path):
    """The airport model, with the successor fan of every primitive flown from
    each entry point on the spawn ring, heading inbound."""
    fig, ax = plt.subplots(figsize=(8, 8))
    _draw_airport(ax, airport)
    for entry in airport.entry_directions:
        p = airport.spawn_point(entry.bearing)
        fan, _ = library.place_all(p[0], p[1], airport.pattern_altitude_msl(), entry.bearing + np.pi)
        for traj in fan:
            ax.plot(traj[0] / 1e3, traj[1] / 1e3, color="tab:blue", lw=0.3, alpha=0.5)
        ax.text(p[0] / 1e3 * 1.12, p[1] / 1e3 * 1.12, entry.name, ha="center", va="center")
    ax.set_aspect("equal")
    ax.set_xlabel("x [km] (along runway 08 -> 26)")
    ax.set_ylabel("y [km] (left of runway 08, ~north)")
    ax.set_title("%s airport model and the %d-primitive fan (%.0f s) at each entry"
                 % (airport.name, library.size, library.duration), fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, path, dpi=110)


def plot_scene(airport, scene, path):
    """The tracks of one TrajAir scene over the runway and the pattern (plan
    view), and their altitude against time."""
    wind = next(iter(scene.tracks.values())).wind[0] if scene.tracks else np.zeros(2)
    tracks = {ident: (tr.t, tr.xyz, None) for ident, tr in scene.tracks.items()}
    plot_tracks(airport, tracks, path, "%s: %d aircraft (o start, [] end), wind towards (%.1f, %.1f) m/s"
                % (scene.name, len(scene.tracks), wind[0], wind[1]))


def plot_tracks(airport, tracks, path, title="", events=()):
    """Tracks ({id: (t, xyz, role or None)}) over the airport in plan view
    (o start, [] end), events [(t, kind, id)] marked where they happened, and
    altitude against time beside it."""
    fig, (ax, ax_z) = plt.subplots(1, 2, figsize=(14, 7), gridspec_kw={"width_ratios": [1.1, 1]})
    _draw_airport(ax, airport)
    role_names = {0: "autonomous", 1: "scripted", 2: "human"}
    for ident, (t, xyz, role) in sorted(tracks.items()):
        label = "aircraft %d" % ident if role is None else "%d (%s)" % (ident, role_names.get(role, "?"))
        line, = ax.plot(xyz[:, 0] / 1e3, xyz[:, 1] / 1e3, lw=1.2, label=label)
        ax.plot(xyz[0, 0] / 1e3, xyz[0, 1] / 1e3, "o", color=line.get_color(), ms=4)
        ax.plot(xyz[-1, 0] / 1e3, xyz[-1, 1] / 1e3, "s", color=line.get_color(), ms=4)
        ax_z.plot(t, xyz[:, 2], color=line.get_color(), lw=1)
    for t, kind, ident in events:
        if ident in tracks and kind not in ("spawn",):
            tt, xyz, _ = tracks[ident]
            i = min(int(np.searchsorted(tt, t)), len(tt) - 1)
            ax.annotate(kind, (xyz[i, 0] / 1e3, xyz[i, 1] / 1e3), fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title or "%d aircraft (o start, [] end)" % len(tracks), fontsize=10)
    ax.legend(loc="lower left", fontsize=7)
    ax.grid(alpha=0.3)
    ax_z.axhline(airport.field_elevation, color="k", lw=1)
    ax_z.axhline(airport.pattern_altitude_msl(), color="orange", lw=1, ls="--")
    ax_z.set_xlabel("sim time [s]")
    ax_z.set_ylabel("altitude MSL [m] (black: field, orange: pattern)")
    ax_z.grid(alpha=0.3)
    _save(fig, path)


def plot_reference_paths(airport, paths, png):
    """Arrival and departure paths over the airport model, one panel per runway."""
    fig, axes = plt.subplots(1, 2, figsize=(14, 7))
    for ax, kind in zip(axes, reference_paths.KINDS):
        _draw_airport(ax, airport)
        for (k, runway, direction), xyz in sorted(paths.items()):
            if k != kind:
                continue
            color = "tab:blue" if runway == airport.runways[0].name else "tab:purple"
            ax.plot(xyz[:, 0] / 1e3, xyz[:, 1] / 1e3, color=color, lw=1)
            end = xyz[0] if kind == track_labels.ARRIVAL else xyz[-1]
            ax.text(end[0] / 1e3, end[1] / 1e3, "%s %s" % (direction, runway), fontsize=7, color=color)
        ax.set_aspect("equal")
        ax.set_title("%s reference paths (blue: runway %s, purple: %s)" % (
            kind, airport.runways[0].name, airport.runways[-1].name), fontsize=10)
        ax.set_xlabel("x [km]")
        ax.set_ylabel("y [km]")
        ax.grid(alpha=0.3)
    _save(fig, png)


def plot_cost_map(cm, out_dir, airport=None):
    """One PNG per altitude band and heading sector, both wind slices side by
    side, into ``out_dir`` (``band<i>_heading<k>.png``); the airport model is
    drawn over them when given. Returns the paths written."""
    os.makedirs(out_dir, exist_ok=True)
    n_wind, n_heading, n_alt, ny, nx = cm.values.shape
    extent = np.array([cm.origin_x, cm.origin_x + nx * cm.cell_size,
                       cm.origin_y, cm.origin_y + ny * cm.cell_size]) / 1e3
    names = cost_map.sector_names(n_heading)
    written = []
    for band in range(n_alt):
        for sector in range(n_heading):
            fig, axes = plt.subplots(1, n_wind, figsize=(6.5 * n_wind, 6), squeeze=False)
            for w, ax in enumerate(axes[0]):
                im = ax.imshow(cm.values[w, sector, band] / 255.0, origin="lower", extent=extent,
                               vmin=0.0, vmax=1.0, cmap="viridis", interpolation="nearest")
                if airport is not None:
                    _draw_airport(ax, airport)
                ax.set_xlim(extent[:2])
                ax.set_ylim(extent[2:])
                ax.set_aspect("equal")
                ax.set_xlabel("x [km]")
                ax.set_ylabel("y [km]")
                wind = ("wind_x >= 0" if w == 1 else "wind_x < 0") if n_wind == 2 else "any wind"
                ax.set_title("%.0f-%.0f m AGL, heading %s, %s" % (
                    cm.band_edges_agl[band], cm.band_edges_agl[band + 1], names[sector], wind), fontsize=9)
            fig.colorbar(im, ax=list(axes[0]), shrink=0.8, label="cost-map value")
            path = os.path.join(out_dir, "band%d_heading%d.png" % (band, sector))
            fig.savefig(path, dpi=80, bbox_inches="tight")
            plt.close(fig)
            written.append(path)
    return written
