"""Reference for the Something-Else index test: read a boxes file with Python's json module and
print, per video id (sorted, JSON-escaped), the number of frames and of boxes, or 'not-a-list'.
Usage: something_else_summary.py BOXES.json"""
import json
import sys

with open(sys.argv[1], encoding="utf-8") as f:
    data = json.load(f)
for video in sorted(data):
    frames = data[video]
    if not isinstance(frames, list):
        print(json.dumps(video), "not-a-list")
        continue
    boxes = sum(len(fr.get("labels", [])) for fr in frames if isinstance(fr, dict))
    print(json.dumps(video), len(frames), boxes)
