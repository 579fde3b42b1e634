#!/usr/bin/env python3
"""Writes the half-turned images of self-play's random scenarios: episode i
of SEED with AGENTS aircraft landing on FROM in calm air, turned by 180
degrees about the airport reference point (each aircraft at the image of its
spawn point, heading turned by 180 degrees, landing on the other runway,
entry named by its new bearing), as OUT/mirror_NN.yaml for `self_play.launch
scenario:=`. The airport is symmetric under that half turn, so flying these
against the original episodes tells a runway's own cost from its scenes'.

    tools/half_turned_scenarios.py --out DIR [--episodes 25] [--agents 3] [--seed 1] [--from-runway 26]

(run with install/ sourced and .venv/bin first on PATH, as `sorts` runs)."""

import argparse
import math
import os

import yaml

from sorts.experiments import episode
from sorts.maps import airport


def half_turned(model, scenario):
    """The scenario's aircraft turned by 180 degrees about the reference point, as YAML-ready dicts."""
    ref = model.reference_point
    others = [r.name for r in model.runways]
    out = []
    for a in scenario.aircraft:
        x, y = 2.0 * ref[0] - a.position[0], 2.0 * ref[1] - a.position[1]
        bearing = math.atan2(y - ref[1], x - ref[0])
        runway = [r for r in others if r != a.runway][0]
        out.append({"id": a.id, "position": [round(float(x), 3), round(float(y), 3), float(a.position[2])],
                    "heading_deg": float(math.degrees(math.remainder(a.heading + math.pi, 2.0 * math.pi))),
                    "airspeed_kt": float(a.airspeed / episode.KT), "runway": runway,
                    "entry": episode.sector_name(model, bearing)})
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--episodes", type=int, default=25)
    parser.add_argument("--agents", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--from-runway", default="26")
    args = parser.parse_args()
    model = airport.load()
    if len(model.runways) != 2:
        parser.error("the half turn swaps the airport's two runways; this airport has %d" % len(model.runways))
    os.makedirs(args.out, exist_ok=True)
    for i in range(args.episodes):
        sc = episode.random_scenario(model, args.agents, episode.episode_seed(args.seed, i), runway=args.from_runway)
        doc = {"name": "mirror_%02d" % i, "wind": [0.0, 0.0, 0.0], "aircraft": half_turned(model, sc)}
        with open(os.path.join(args.out, "mirror_%02d.yaml" % i), "w") as f:
            yaml.safe_dump(doc, f, sort_keys=False)
    print("wrote %d half-turned scenarios to %s" % (args.episodes, args.out))


if __name__ == "__main__":
    main()
