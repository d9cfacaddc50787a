"""Checks freehoi's libtorch TOUCH model against the Python reference (bench/python/touch_reference.py).

Usage: touch_reference_check.py DIR
DIR holds what the C++ test wrote: config.json, model.pt (torch::save of the TouchNet),
inputs.pt and outputs.pt (torch::pickle_save of lists of tensors; two more inputs, token
features and their padding, when the model pools token features). Builds the reference model
from the config, copies the C++ weights in by name (names and shapes must match exactly), runs
the same forward passes and prints a JSON object of the largest absolute differences.
"""
import json
import os
import sys

import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench", "python"))
import touch_reference as ref  # noqa: E402

d = sys.argv[1]
cfg = ref.Config(**json.load(open(os.path.join(d, "config.json"))))
net = ref.TouchNet(cfg)
ref.load_cpp_weights(net, os.path.join(d, "model.pt"))
net.eval()
inp = torch.load(os.path.join(d, "inputs.pt"))
out = torch.load(os.path.join(d, "outputs.pt"))
(tokens, offsets, obj, scale, contact, hand, hand_contact, z, x_t, step, ssc, dsc, keep) = inp[:13]
with torch.no_grad():
    text = net.text(tokens, offsets)
    local, cond = net.object_cvae.condition(obj[:, :, :6], scale, text)
    mu, logvar = net.object_cvae.encode(local, cond, contact)
    logits = net.object_cvae.decode(local, cond, z)
    x0 = net.diffusion(x_t, step, obj, hand, scale, ssc, dsc, keep)
    mine = [text, mu, logvar, logits, x0]
    names = ["text", "cvae_mu", "cvae_logvar", "cvae_logits", "diffusion_x0"]
    if len(inp) > 13:  # token features from outside and their padding: TokenPooling
        mine.append(net.text_pooling(inp[13], inp[14]))
        names.append("text_pooling")
result = {n: float((a - b).abs().max()) for n, a, b in zip(names, mine, out)}
result["scale_of_x0"] = float(out[4].abs().max())
result["parameters"] = sum(p.numel() for p in net.parameters())
print(json.dumps(result))
