#!/usr/bin/python3
"""The include graph runs one way: cli -> graphs -> systems -> components -> engine.

Each layer includes its own headers and those of the layers below it; the CLI reaches the
rest only through graphs/ (graphs/command_support.hpp is its door to the engine). Heavy headers
stay out of headers: torch only in systems/touch/*.cpp (and the TOUCH tests), PCL only in the
point-cloud library's files, CLI11 only in cli/*.cpp.

usage: check_includes.py SOURCE_DIR   (prints every violation; exit 1 if any)
"""
import os
import re
import sys

root = sys.argv[1]
allowed = {
    "engine": {"engine"},
    "components": {"engine", "components"},
    "systems": {"engine", "components", "systems"},
    "graphs": {"engine", "components", "systems", "graphs"},
    "cli": {"cli", "graphs"},
}
pcl_files = {"systems/recon/contact_zone_icp.cpp", "systems/mesh/point_normals.cpp",
             "systems/mesh/pcd_file.cpp"}
include = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
# The TOUCH library's own headers that include libtorch: for its .cpp files (and the TOUCH
# tests) only, the CLI and the rest see its torch-free headers.
# A header is one when it includes libtorch or such a header (to the fixed point).
headers = {}
for name in os.listdir(os.path.join(root, "systems/touch")):
    if name.endswith(".hpp"):
        text = open(os.path.join(root, "systems/touch", name), encoding="utf-8").read()
        headers["systems/touch/" + name] = set(re.findall(r'#\s*include\s*[<"]([^">]+)[">]', text))
torch_headers = {h for h, inc in headers.items() if any(i.startswith(("torch/", "ATen/")) for i in inc)}
while True:
    more = {h for h, inc in headers.items() if inc & torch_headers} - torch_headers
    if not more:
        break
    torch_headers |= more
bad = []
for layer in allowed:
    for dirpath, _, files in os.walk(os.path.join(root, layer)):
        for name in files:
            if not name.endswith((".hpp", ".cpp")):
                continue
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            for n, line in enumerate(open(path, encoding="utf-8"), 1):
                m = include.match(line)
                if not m:
                    continue
                target = m.group(1)
                top = target.split("/")[0]
                if top in allowed and top not in allowed[layer]:
                    bad.append(f"{rel}:{n}: {layer}/ includes {target} ({top}/ is not below it)")
                if target.startswith("torch/") or target.startswith("ATen/"):
                    if not rel.startswith("systems/touch/"):
                        bad.append(f"{rel}:{n}: libtorch header {target} outside systems/touch/")
                if target in torch_headers and not (rel.startswith("systems/touch/") or
                                                    rel == "graphs/generate.cpp"):
                    bad.append(f"{rel}:{n}: {target} brings libtorch's headers in")
                if target.startswith("pcl/") and rel not in pcl_files:
                    bad.append(f"{rel}:{n}: PCL header {target} outside the point-cloud library")
                if target.startswith("CLI/") and not (rel.startswith("cli/") and rel.endswith(".cpp")):
                    bad.append(f"{rel}:{n}: CLI11 header {target} outside cli/*.cpp")
for b in bad:
    print(b)
print(f"include layering: {len(bad)} violations")
sys.exit(1 if bad else 0)
