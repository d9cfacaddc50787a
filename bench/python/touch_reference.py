"""TOUCH's networks in Python PyTorch: the reference for freehoi's libtorch model.

The same modules, parameter names and equations as systems/touch/touch_model.{hpp,cpp}, written
independently in Python. Used by
  - tests/touch/test_touch_reference.py: the C++ model's weights (torch.jit.load of its
    checkpoint) loaded into this one give the same outputs from the same inputs;
  - bench/python/touch_step.py: one training step, the baseline of the C++ step's time.
Run with Debian's /usr/bin/python3 (python3-torch 1.13).
"""
import math

import torch
import torch.nn as nn
import torch.nn.functional as F

HAND_TOKENS = 17
GLOBAL_ROT, TRANSL = 15, 16


class Config:
    def __init__(self, **kw):
        self.object_points = 3000
        self.hand_vertices = 0
        self.text_dim = 512
        self.hash_buckets = 8192
        self.external_text_dim = 0  # > 0: caption features from outside, through TextProjection
        self.external_text_tokens = False  # per-token features, through TokenPooling
        self.text_pool_heads = 8
        self.point_width = 256
        self.cvae_latent = 64
        self.kl_weight = 0.01
        self.latent = 512
        self.layers = 8
        self.heads = 4
        self.feed_forward = 1024
        self.dropout = 0.1
        self.local_object = 128
        self.local_hand = 64
        self.first_local_block = 4
        self.condition_drop = 0.1
        self.diffusion_steps = 100
        self.lambda_simple, self.lambda_global, self.lambda_dmap = 1.0, 0.1, 0.1
        # The refiner stage's weights (trained in C++ only: its physical losses are freehoi's).
        self.refiner_simple, self.refiner_global, self.refiner_physics = 5.0, 0.1, 0.1
        self.refiner_pene, self.refiner_contact, self.refiner_cycle = 100.0, 100.0, 10.0
        self.refiner_self, self.refiner_anatomy = 10000.0, 0.1
        # Ablations: each False takes one input from the model (touch_config.hpp).
        self.contact_guidance, self.ssc_condition, self.dsc_condition = True, True, True
        for k, v in kw.items():
            if not hasattr(self, k):
                raise KeyError(k)
            setattr(self, k, v)


def attention(c):
    return nn.MultiheadAttention(c.latent, c.heads, dropout=c.dropout)


def attend(mha, q, kv):
    kv_t = kv.transpose(0, 1)
    return mha(q.transpose(0, 1), kv_t, kv_t, need_weights=False)[0].transpose(0, 1)


class TextEncoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.table = nn.EmbeddingBag(c.hash_buckets, c.text_dim, mode="mean")
        self.norm = nn.LayerNorm(c.text_dim)

    def forward(self, tokens, offsets):
        return self.norm(self.table(tokens, offsets))


class PointNet(nn.Module):
    def __init__(self, cin, width):
        super().__init__()
        self.l1, self.l2, self.l3 = nn.Linear(cin, 64), nn.Linear(64, 128), nn.Linear(128, width)

    def forward(self, x):
        local = self.l3(F.relu(self.l2(F.relu(self.l1(x)))))
        return local, local.max(1)[0]


class ContactCvae(nn.Module):
    def __init__(self, cin, scale_input, c):
        super().__init__()
        w = c.point_width
        self.scale_input = scale_input
        self.text_input = c.dsc_condition
        self.pointnet = PointNet(cin, w)
        self.cond_proj = nn.Linear(w + (1 if scale_input else 0) + c.text_dim, w)
        self.enc = nn.Linear(w + 1, w)
        self.enc_out = nn.Linear(2 * w, 2 * c.cvae_latent)
        self.dec1 = nn.Linear(2 * w + c.cvae_latent, 128)
        self.dec2 = nn.Linear(128, 1)

    def condition(self, points, scale, text):
        local, glob = self.pointnet(points)
        text = text if self.text_input else torch.zeros_like(text)
        parts = [glob] + ([scale] if self.scale_input else []) + [text]
        return local, F.relu(self.cond_proj(torch.cat(parts, 1)))

    def encode(self, local, cond, contact):
        h = F.relu(self.enc(torch.cat([local, contact.unsqueeze(-1)], -1)))
        mu, logvar = self.enc_out(torch.cat([h.max(1)[0], cond], 1)).chunk(2, 1)
        return mu, logvar

    def decode(self, local, cond, z):
        n = local.shape[1]
        x = torch.cat([local, cond.unsqueeze(1).expand(-1, n, -1), z.unsqueeze(1).expand(-1, n, -1)], -1)
        return self.dec2(F.relu(self.dec1(x))).squeeze(-1)

    def forward(self, points, scale, text, contact):
        local, cond = self.condition(points, scale, text)
        mu, logvar = self.encode(local, cond, contact)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar)
        return self.decode(local, cond, z), mu, logvar


class FeatureSelector(nn.Module):
    def __init__(self, width, count, c):
        super().__init__()
        self.proj = nn.Linear(width + 1, c.latent)
        self.queries = nn.Parameter(torch.randn(count, c.latent) * 0.02)
        self.attention = attention(c)

    def forward(self, local, contact):
        kv = self.proj(torch.cat([local, contact.unsqueeze(-1)], -1))
        q = self.queries.unsqueeze(0).expand(local.shape[0], -1, -1)
        return attend(self.attention, q, kv)


class DitBlock(nn.Module):
    def __init__(self, cond_dim, local, c):
        super().__init__()
        self.has_local = local
        self.film = nn.Linear(cond_dim, 2 * c.latent)
        self.ln1 = nn.LayerNorm(c.latent)
        if local:
            self.ln2 = nn.LayerNorm(c.latent)
            self.cross = attention(c)
        self.ln3 = nn.LayerNorm(c.latent)
        self.self = attention(c)
        self.ln4 = nn.LayerNorm(c.latent)
        self.ff1 = nn.Linear(c.latent, c.feed_forward)
        self.ff2 = nn.Linear(c.feed_forward, c.latent)
        self.dropout = nn.Dropout(c.dropout)

    def forward(self, x, y_glb, y_loc):
        gamma, beta = self.film(y_glb).unsqueeze(1).chunk(2, -1)
        x = self.ln1(x) * (1 + gamma) + beta
        if self.has_local:
            x = x + self.dropout(attend(self.cross, self.ln2(x), y_loc))
        h = self.ln3(x)
        x = x + self.dropout(attend(self.self, h, h))
        return x + self.dropout(self.ff2(self.dropout(F.gelu(self.ff1(self.ln4(x))))))


class DiffusionTransformer(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.c = c
        w, d, t = c.point_width, c.latent, c.text_dim
        self.object_net = PointNet(7, w)
        self.hand_net = PointNet(4, w)
        self.select_object = FeatureSelector(w, c.local_object, c)
        self.select_hand = FeatureSelector(w, c.local_hand, c)
        self.token_in = nn.Linear(3, d)
        self.position = nn.Parameter(torch.randn(HAND_TOKENS, d) * 0.02)
        self.time1, self.time2 = nn.Linear(d, d), nn.Linear(d, d)
        self.blocks = nn.ModuleList(
            DitBlock((w + 1 + t + d) if i >= c.first_local_block else (2 * w + 1 + t + d),
                     i >= c.first_local_block, c) for i in range(c.layers))
        self.out_norm = nn.LayerNorm(d)
        self.token_out = nn.Linear(d, 3)

    def step_embedding(self, step):
        half = self.c.latent // 2
        freqs = torch.exp(torch.arange(half, dtype=torch.float32) * (-math.log(10000.0) / half))
        args = step.float().unsqueeze(1) * freqs.unsqueeze(0)
        return torch.cat([torch.cos(args), torch.sin(args)], 1)

    def forward(self, x_t, step, obj, hand, scale, ssc, dsc, keep):
        if not self.c.contact_guidance:
            obj, hand = obj.clone(), hand.clone()
            obj[:, :, 6] = 0
            hand[:, :, 3] = 0
        ssc = ssc if self.c.ssc_condition else torch.zeros_like(ssc)
        dsc = dsc if self.c.dsc_condition else torch.zeros_like(dsc)
        obj_local, obj_glb = self.object_net(obj)
        hand_local, hand_glb = self.hand_net(hand)
        k = lambda i: keep[:, i:i + 1]
        f_obj, f_hand, s = obj_glb * k(0), hand_glb * k(1), scale * k(2)
        t = self.time2(F.gelu(self.time1(self.step_embedding(step))))
        y_first = torch.cat([f_obj, f_hand, s, ssc * k(3), t], 1)
        y_second = torch.cat([f_hand, s, dsc * k(4), t], 1)
        y_loc = torch.cat([self.select_object(obj_local, obj[:, :, 6]),
                           self.select_hand(hand_local, hand[:, :, 3])], 1)
        x = self.token_in(x_t) + self.position.unsqueeze(0)
        for b in self.blocks:
            x = b(x, y_second if b.has_local else y_first, y_loc)
        return self.token_out(self.out_norm(x))


class TextProjection(nn.Module):
    """Caption features from outside (e.g. Qwen-7B's 4096) to text_dim: Linear, GELU, LayerNorm."""

    def __init__(self, in_features, c):
        super().__init__()
        self.linear = nn.Linear(in_features, c.text_dim)
        self.norm = nn.LayerNorm(c.text_dim)

    def forward(self, features):
        return self.norm(F.gelu(self.linear(features)))


class TokenPooling(nn.Module):
    """Token features from outside (BERT / MPNet: 768 per token) to one text_dim vector: a
    learned query attends over the tokens (padding masked), then Linear, GELU, LayerNorm."""

    def __init__(self, in_features, c):
        super().__init__()
        self.query = nn.Parameter(torch.zeros(1, 1, in_features))
        self.attention = nn.MultiheadAttention(in_features, c.text_pool_heads)
        self.linear = nn.Linear(in_features, c.text_dim)
        self.norm = nn.LayerNorm(c.text_dim)

    def forward(self, tokens, padding):
        """tokens (B, L, D), padding (B, L) bool (True: not a token) -> (B, text_dim)"""
        q = self.query.expand(1, tokens.shape[0], -1)
        kv = tokens.transpose(0, 1)
        pooled = self.attention(q, kv, kv, key_padding_mask=padding, need_weights=False)[0][0]
        return self.norm(F.gelu(self.linear(pooled)))


class TouchNet(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.text = TextEncoder(c)
        if c.external_text_dim > 0 and c.external_text_tokens:
            self.text_pooling = TokenPooling(c.external_text_dim, c)
        elif c.external_text_dim > 0:
            self.text_projection = TextProjection(c.external_text_dim, c)
        self.object_cvae = ContactCvae(6, True, c)
        self.hand_cvae = ContactCvae(4, False, c)
        self.diffusion = DiffusionTransformer(c)
        self.refiner = DiffusionTransformer(c)


def load_cpp_weights(net, path):
    """Copies the parameters of a freehoi checkpoint (model.pt) into `net`, by name."""
    cpp = dict(torch.jit.load(path).named_parameters())
    mine = dict(net.named_parameters())
    if set(cpp) != set(mine):
        raise ValueError("parameter names differ: only C++ %s; only Python %s"
                         % (sorted(set(cpp) - set(mine))[:5], sorted(set(mine) - set(cpp))[:5]))
    with torch.no_grad():
        for k, v in cpp.items():
            if v.shape != mine[k].shape:
                raise ValueError("%s: C++ %s, Python %s" % (k, tuple(v.shape), tuple(mine[k].shape)))
            mine[k].copy_(v)
