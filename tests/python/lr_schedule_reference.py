"""PyTorch's own schedulers for freehoi's learning-rate schedule (systems/touch/lr_schedule.hpp).

    lr_schedule_reference.py LR STEPS WARMUP FINAL [STEPS WARMUP FINAL ...]

For each (STEPS, WARMUP, FINAL) prints one line of STEPS rates: a LinearLR warm-up from LR / W
to LR over W = round(WARMUP * STEPS) steps, then CosineAnnealingLR from LR to FINAL * LR over
the remaining STEPS - W, joined by SequentialLR (FINAL < 0: constant after the warm-up). The
rate of step k is the optimiser's rate when it takes step k.
"""
import sys
import warnings

import torch

warnings.filterwarnings("ignore")  # SequentialLR's own deprecation notice


def rates(lr, steps, warmup, final):
    w = int(round(warmup * steps))
    opt = torch.optim.SGD([torch.zeros(1, requires_grad=True)], lr=lr)
    after = (torch.optim.lr_scheduler.ConstantLR(opt, factor=1.0, total_iters=0) if final < 0
             else torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=steps - w,
                                                              eta_min=final * lr))
    if w > 0:
        warm = torch.optim.lr_scheduler.LinearLR(opt, start_factor=1.0 / w, end_factor=1.0,
                                                 total_iters=max(w - 1, 1))
        sched = torch.optim.lr_scheduler.SequentialLR(opt, [warm, after], milestones=[w])
    else:
        sched = after
    out = []
    for _ in range(steps):
        out.append(opt.param_groups[0]["lr"])
        opt.step()
        sched.step()
    return out


lr = float(sys.argv[1])
cases = sys.argv[2:]
for i in range(0, len(cases), 3):
    r = rates(lr, int(cases[i]), float(cases[i + 1]), float(cases[i + 2]))
    print(" ".join(repr(x) for x in r))
