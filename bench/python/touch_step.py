"""One TOUCH training step in Python PyTorch (the baseline of bench/touch_bench.cpp).

Usage: touch_step.py BATCH STEPS THREADS N_HAND
The reference networks (touch_reference.py) at the paper's sizes, random inputs of the shapes
freehoi's batches have (N_O = 3000 object points, N_HAND hand vertices), Adam. Times STEPS steps
of each stage after one warm-up step and prints seconds per step as JSON:
  cvae:      both contact CVAEs and the text encoder, L_focal + L_dice + 0.01 L_KL
  diffusion: the diffusion transformer, L_diff + 0.1 (|r^ - r| + |T^ - T|) (no d_map: the hand
             model is freehoi's C++; the C++ bench times that term apart)
Run with /usr/bin/python3 (Debian's python3-torch 1.13).
"""
import json
import math
import os
import sys
import time

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(__file__))
import touch_reference as ref  # noqa: E402

batch, steps, threads, n_hand = (int(a) for a in sys.argv[1:5])
torch.set_num_threads(threads)
torch.manual_seed(0)
c = ref.Config(hand_vertices=n_hand)
net = ref.TouchNet(c)
net.train()
n = c.object_points

obj = torch.rand(batch, n, 6)
obj_contact = (torch.rand(batch, n) > 0.8).float()
scale = torch.rand(batch, 1) * 0.1 + 0.05
hand_rest = torch.rand(batch, n_hand, 3)
part_mask = (torch.rand(batch, n_hand) > 0.5).float()
hand_contact = (torch.rand(batch, n_hand) > 0.8).float()
x0 = torch.randn(batch, ref.HAND_TOKENS, 3)
tokens = torch.randint(0, c.hash_buckets, (batch * 12,))
offsets = torch.arange(batch) * 12


def focal(logits, y, alpha=0.25, gamma=2.0):
    p = torch.sigmoid(logits)
    ce = F.binary_cross_entropy_with_logits(logits, y, reduction="none")
    p_t = p * y + (1 - p) * (1 - y)
    a_t = alpha * y + (1 - alpha) * (1 - y)
    return (a_t * (1 - p_t) ** gamma * ce).mean()


def dice(logits, y):
    p = torch.sigmoid(logits).flatten(1)
    y = y.flatten(1)
    return (1 - (2 * (p * y).sum(1) + 1) / (p.sum(1) + y.sum(1) + 1)).mean()


def kl(mu, logvar):
    return (-0.5 * (1 + logvar - mu ** 2 - logvar.exp()).sum(1)).mean()


def cvae_loss():
    f = net.text(tokens, offsets)
    ol, om, ov = net.object_cvae(obj, scale, f, obj_contact)
    hl, hm, hv = net.hand_cvae(torch.cat([hand_rest, part_mask.unsqueeze(-1)], -1), None, f, hand_contact)
    return (focal(ol, obj_contact) + focal(hl, hand_contact) + dice(ol, obj_contact)
            + dice(hl, hand_contact) + c.kl_weight * (kl(om, ov) + kl(hm, hv)))


T = c.diffusion_steps
f_ = lambda t: math.cos((t / T + 0.008) / 1.008 * math.pi / 2) ** 2
abar = torch.tensor([f_(t + 1) / f_(0) for t in range(T)], dtype=torch.float32)


def diffusion_loss():
    with torch.no_grad():
        ssc = net.text(tokens, offsets)
        dsc = net.text(tokens, offsets)
    keep = (torch.rand(batch, 5) >= c.condition_drop).float()
    step = torch.randint(0, T, (batch,))
    a = abar[step].reshape(batch, 1, 1)
    x_t = a.sqrt() * x0 + (1 - a).sqrt() * torch.randn_like(x0)
    o = torch.cat([obj, obj_contact.unsqueeze(-1)], -1)
    h = torch.cat([hand_rest, hand_contact.unsqueeze(-1)], -1)
    x0_hat = net.diffusion(x_t, step, o, h, scale, ssc, dsc, keep)
    return ((x0_hat - x0) ** 2).mean() + c.lambda_global * (
        (x0_hat[:, 15] - x0[:, 15]).abs().mean() + (x0_hat[:, 16] - x0[:, 16]).abs().mean())


out = {}
for name, loss_fn, params in [
        ("cvae", cvae_loss, list(net.text.parameters()) + list(net.object_cvae.parameters())
         + list(net.hand_cvae.parameters())),
        ("diffusion", diffusion_loss, list(net.diffusion.parameters()))]:
    opt = torch.optim.Adam(params, lr=1e-4)
    for i in range(steps + 1):
        if i == 1:
            start = time.perf_counter()
        opt.zero_grad()
        loss = loss_fn()
        loss.backward()
        opt.step()
    out[name] = (time.perf_counter() - start) / steps
print(json.dumps(out))
