#!/usr/bin/env python3
"""One photo simulated in the geocentric frame, its control once in UTM 23S (data/aerial_utm.txt)
and once in latitude/longitude in d:m:s (data/aerial_latlon.txt), resected by resect --json:
both give the same adjustment; the UTM centre converted by cs2cs is the latitude/longitude one;
and the centre lies within 3 σ of the truth the files' comment gives.

    crs_same_pose.py RESECT DATA_DIR
"""
import json
import re
import subprocess
import sys

resect, data = sys.argv[1], sys.argv[2]


def run(name):
    out = subprocess.run([resect, "--json", f"{data}/{name}"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


utm, geo = run("aerial_utm.txt"), run("aerial_latlon.txt")
# the same local frame (the same control) and the same adjustment in it
for key in ("X0", "Y0", "Z0"):
    assert abs(utm["eop"][key] - geo["eop"][key]) < 1e-4, (key, utm["eop"][key], geo["eop"][key])
for key in ("omega", "phi", "kappa"):
    assert abs(utm["eop"][key] - geo["eop"][key]) < 1e-6, key
# the centre in UTM, converted by cs2cs, is the centre in latitude and longitude
e, n, h = utm["georeference"]["projection_centre"]
lat, lon, h_geo = geo["georeference"]["projection_centre"]
cs2cs = subprocess.run(["cs2cs", "-d", "10", "EPSG:31983", "EPSG:4989"], input=f"{e} {n} {h}\n",
                       capture_output=True, text=True, check=True)
clat, clon, ch = map(float, cs2cs.stdout.split())
assert abs(clat - lat) < 1e-9 and abs(clon - lon) < 1e-9 and abs(ch - h_geo) < 1e-4, \
    (clat, lat, clon, lon, ch, h_geo)
# within 3 σ of the truth
comment = open(f"{data}/aerial_utm.txt", encoding="utf-8").read()
truth = [float(v) for v in re.search(r"E ([0-9.]+) m, N ([0-9.]+) m, h ([0-9.]+) m", comment).groups()]
sd = utm["georeference"]["projection_centre_std_enu_m"]
for k in range(3):
    assert abs([e, n, h][k] - truth[k]) < 3 * sd[k], (k, [e, n, h][k], truth[k], sd[k])
print("ok: UTM and latitude/longitude give one pose, within 3 σ of the truth")
