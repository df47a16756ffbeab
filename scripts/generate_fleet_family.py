#!/usr/bin/python3
"""Writes the generated fleet families of issue 24 (instances/fleet/README.md).

Each file is a fleet area of S parallel sections (S = 2 or 3), one vehicle per section, at a
section spacing of 0.25, 0.5, 1, 2 or 4 Ly. Every section is the 6-km `small`-like template with
its own thermocline depth, internal-wave phase and displacement (drawn from a seeded generator),
inline, so a file is self-contained. Usage:

    /usr/bin/python3 scripts/generate_fleet_family.py [--out instances/fleet] [--per-spacing 4] [--seed 24]
"""
import argparse
import json
import os
import random

SPACINGS_LY = [0.25, 0.5, 1.0, 2.0, 4.0]
LY_M = 1000.0


def section(rng):
    z = rng.uniform(15, 35)
    return {
        "name": "fleet-section",
        "section": {"max_range_m": 6000, "bathymetry_m": [[0, 90], [3000, 90], [6000, round(rng.uniform(95, 120), 1)]]},
        "svp": {
            "grid": {"ranges_m": {"start": 0, "stop": 6000, "step": 500}, "depths_m": {"start": 0, "stop": 120, "step": 5}},
            "model": {"type": "thermocline", "surface_speed_m_s": 1514,
                      "thermocline_depth_m": [[0, round(z, 2)], [6000, round(z + rng.uniform(-8, 8), 2)]],
                      "thermocline_thickness_m": 10, "speed_drop_m_s": 24,
                      "displacement_rms_m": round(rng.uniform(0.6, 1.2), 3),
                      "internal_wave": {"amplitude_m": 2, "wavelength_m": 3000, "phase_deg": round(rng.uniform(0, 360), 1)}},
            "Lr_m": 800, "Lz_m": 5, "noise_variance_m2_s2": 0.04,
        },
        "auv": {"speed_m_s": 1.54, "ctd_rate_hz": 1, "max_pitch_deg": 1.2,
                "depth_min_m": 5, "depth_max_m": 65, "seabed_clearance_m": 5, "start_depth_m": 5},
        "graph": {"stage_spacing_m": 1000, "level_spacing_m": 10},
        "oa_grid": {"range_step_m": 125, "depth_step_m": 2.5},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "instances", "fleet"))
    ap.add_argument("--per-spacing", type=int, default=4)
    ap.add_argument("--seed", type=int, default=24)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    for S in (2, 3):
        folder = os.path.join(a.out, f"sections{S}")
        os.makedirs(folder, exist_ok=True)
        for sp in SPACINGS_LY:
            for i in range(a.per_spacing):
                name = f"fleet{S}-sp{sp:g}ly-{i}"
                doc = {
                    "$schema": "../fleet.schema.json",
                    "name": name,
                    "description": f"{S} sections {sp:g} Ly = {sp * LY_M:g} m apart, one vehicle each (generated, seed {a.seed})",
                    "fleet": {
                        "Ly_m": LY_M,
                        "sections": [{"y_m": s * sp * LY_M, "instance": section(rng)} for s in range(S)],
                        "vehicles": [{"name": f"auv{s}", "section": s} for s in range(S)],
                    },
                }
                with open(os.path.join(folder, name + ".json"), "w") as f:
                    json.dump(doc, f, indent=1)
                    f.write("\n")


if __name__ == "__main__":
    main()
