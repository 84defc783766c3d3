#!/usr/bin/python3
"""Writes the TorchScript test models: the real architectures of the model
families spatialpin runs in-process (Depth Anything V2 = DINOv2 ViT + DPT
head, SAM = ViT image encoder + prompt encoder + two-way mask decoder, LaMa =
FFC ResNet with torch.fft, a ResNet FOV regressor), with seeded random
weights and reduced width, depth and resolution.

Beside each model it writes the fixed input image it was run on, the card
spatialpin reads, and torch's raw outputs (little-endian float32 .bin with a
.shape.json), so the C++ tests compare our output with torch's.

  /usr/bin/python3 scripts/make_torch_models.py            # test models (committed)
  /usr/bin/python3 scripts/make_torch_models.py --full DIR # full-size shapes for `spatialpin bench`

Run with Debian's python3-torch 1.13.1: a file saved by a newer PyTorch may
not load in LibTorch 1.13 (README "Compatibility").
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "src", "spatialpin", "models", "testdata", "torchscript")
IMAGENET_MEAN, IMAGENET_STD = [0.485, 0.456, 0.406], [0.229, 0.224, 0.225]
SAM_MEAN, SAM_STD = [123.675 / 255, 116.28 / 255, 103.53 / 255], [58.395 / 255, 57.12 / 255, 57.375 / 255]


# ---------------------------------------------------------------- DINOv2 ViT
class Attention(nn.Module):
    def __init__(self, dim, heads):
        super().__init__()
        self.heads, self.scale = heads, (dim // heads) ** -0.5
        self.qkv, self.proj = nn.Linear(dim, dim * 3), nn.Linear(dim, dim)

    def forward(self, x):
        b, n, c = x.shape
        qkv = self.qkv(x).reshape(b, n, 3, self.heads, c // self.heads).permute(2, 0, 3, 1, 4)
        q, k, v = qkv[0], qkv[1], qkv[2]
        attn = (q * self.scale) @ k.transpose(-2, -1)
        x = (attn.softmax(dim=-1) @ v).transpose(1, 2).reshape(b, n, c)
        return self.proj(x)


class LayerScale(nn.Module):
    def __init__(self, dim):
        super().__init__()
        self.gamma = nn.Parameter(torch.full((dim,), 1.0))

    def forward(self, x):
        return x * self.gamma


class VitBlock(nn.Module):
    def __init__(self, dim, heads):
        super().__init__()
        self.norm1, self.attn, self.ls1 = nn.LayerNorm(dim, eps=1e-6), Attention(dim, heads), LayerScale(dim)
        self.norm2, self.ls2 = nn.LayerNorm(dim, eps=1e-6), LayerScale(dim)
        self.mlp = nn.Sequential(nn.Linear(dim, 4 * dim), nn.GELU(), nn.Linear(4 * dim, dim))

    def forward(self, x):
        x = x + self.ls1(self.attn(self.norm1(x)))
        return x + self.ls2(self.mlp(self.norm2(x)))


class Dinov2(nn.Module):
    """Patch-14 ViT with a class token and bicubic-interpolated position
    embeddings, as DINOv2 runs at any multiple of 14."""

    def __init__(self, dim, depth, heads, pretrain_grid=37):
        super().__init__()
        self.patch_embed = nn.Conv2d(3, dim, 14, 14)
        self.cls_token = nn.Parameter(torch.randn(1, 1, dim) * 0.02)
        self.pos_embed = nn.Parameter(torch.randn(1, pretrain_grid * pretrain_grid + 1, dim) * 0.02)
        self.blocks = nn.ModuleList([VitBlock(dim, heads) for _ in range(depth)])
        self.norm = nn.LayerNorm(dim, eps=1e-6)
        self.grid = pretrain_grid

    def forward(self, x, taps):
        b, _, h, w = x.shape
        x = self.patch_embed(x).flatten(2).transpose(1, 2)
        pos = self.pos_embed[:, 1:].reshape(1, self.grid, self.grid, -1).permute(0, 3, 1, 2)
        pos = F.interpolate(pos, size=(h // 14, w // 14), mode="bicubic", align_corners=False)
        pos = pos.permute(0, 2, 3, 1).flatten(1, 2)
        x = torch.cat([self.cls_token.expand(b, -1, -1), x], 1) + torch.cat([self.pos_embed[:, :1], pos], 1)
        outs = []
        for i, blk in enumerate(self.blocks):
            x = blk(x)
            if i in taps:
                outs.append(self.norm(x)[:, 1:])
        return outs


# ------------------------------------------------------------------ DPT head
class ResidualConvUnit(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.conv1, self.conv2 = nn.Conv2d(c, c, 3, 1, 1), nn.Conv2d(c, c, 3, 1, 1)

    def forward(self, x):
        return x + self.conv2(F.relu(self.conv1(F.relu(x))))


class FeatureFusion(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.res1, self.res2, self.out = ResidualConvUnit(c), ResidualConvUnit(c), nn.Conv2d(c, c, 1)

    def forward(self, x, skip, size):
        if skip is not None:
            x = x + self.res1(skip)
        x = F.interpolate(self.res2(x), size=size, mode="bilinear", align_corners=True)
        return self.out(x)


class DepthAnythingV2(nn.Module):
    """DINOv2 encoder + DPT head (reassemble 4 taps at 4x, 2x, 1x, 1/2x,
    fuse coarse to fine, head to one map at the input size). Relative models
    end in ReLU (disparity); metric ones in sigmoid * max_depth."""

    def __init__(self, dim=32, depth=4, heads=2, feat=16, chans=(8, 16, 32, 32), max_depth=None):
        super().__init__()
        self.pretrained = Dinov2(dim, depth, heads)
        self.taps = [depth // 4 - 1 + i * (depth // 4) for i in range(4)] if depth >= 4 else [0] * 4
        self.projects = nn.ModuleList([nn.Conv2d(dim, c, 1) for c in chans])
        self.resize = nn.ModuleList([nn.ConvTranspose2d(chans[0], chans[0], 4, 4), nn.ConvTranspose2d(chans[1], chans[1], 2, 2),
                                     nn.Identity(), nn.Conv2d(chans[3], chans[3], 3, 2, 1)])
        self.layer_rn = nn.ModuleList([nn.Conv2d(c, feat, 3, 1, 1, bias=False) for c in chans])
        self.fusion = nn.ModuleList([FeatureFusion(feat) for _ in range(4)])
        self.head1 = nn.Conv2d(feat, feat // 2, 3, 1, 1)
        self.head2 = nn.Sequential(nn.Conv2d(feat // 2, 8, 3, 1, 1), nn.ReLU(), nn.Conv2d(8, 1, 1))
        self.max_depth = max_depth

    def forward(self, x):
        h, w = x.shape[-2:]
        gh, gw = h // 14, w // 14
        feats = self.pretrained(x, self.taps)
        layers = []
        for i, f in enumerate(feats):
            f = f.permute(0, 2, 1).reshape(f.shape[0], f.shape[-1], gh, gw)
            layers.append(self.layer_rn[i](self.resize[i](self.projects[i](f))))
        p = self.fusion[3](layers[3], None, layers[2].shape[-2:])
        p = self.fusion[2](p, layers[2], layers[1].shape[-2:])
        p = self.fusion[1](p, layers[1], layers[0].shape[-2:])
        p = self.fusion[0](p, layers[0], (gh * 8, gw * 8))
        p = F.interpolate(self.head1(p), size=(h, w), mode="bilinear", align_corners=True)
        out = self.head2(p)
        out = torch.sigmoid(out) * self.max_depth if self.max_depth else F.relu(out)
        return out.squeeze(1)


# -------------------------------------------------------------- ResNet FOV
class BasicBlock(nn.Module):
    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1, self.bn1 = nn.Conv2d(cin, cout, 3, stride, 1, bias=False), nn.BatchNorm2d(cout)
        self.conv2, self.bn2 = nn.Conv2d(cout, cout, 3, 1, 1, bias=False), nn.BatchNorm2d(cout)
        self.down = None
        if stride != 1 or cin != cout:
            self.down = nn.Sequential(nn.Conv2d(cin, cout, 1, stride, bias=False), nn.BatchNorm2d(cout))

    def forward(self, x):
        idt = x if self.down is None else self.down(x)
        return F.relu(self.bn2(self.conv2(F.relu(self.bn1(self.conv1(x))))) + idt)


class ResNetFov(nn.Module):
    """ResNet-18's layout (7x7 stem, max pool, 4 stages of basic blocks,
    global pool) regressing the vertical FOV in degrees: 20 + 100 sigmoid."""

    def __init__(self, widths=(8, 16, 32, 64), blocks=(2, 2, 2, 2)):
        super().__init__()
        self.stem = nn.Sequential(nn.Conv2d(3, widths[0], 7, 2, 3, bias=False), nn.BatchNorm2d(widths[0]), nn.ReLU(),
                                  nn.MaxPool2d(3, 2, 1))
        layers, cin = [], widths[0]
        for i, (w, n) in enumerate(zip(widths, blocks)):
            for j in range(n):
                layers.append(BasicBlock(cin, w, 2 if (j == 0 and i > 0) else 1))
                cin = w
        self.layers = nn.Sequential(*layers)
        self.fc = nn.Linear(cin, 1)

    def forward(self, x):
        x = F.adaptive_avg_pool2d(self.layers(self.stem(x)), 1).flatten(1)
        return 20 + 100 * torch.sigmoid(self.fc(x))


# ------------------------------------------------------------------- SAM
class LayerNorm2d(nn.Module):
    def __init__(self, c, eps=1e-6):
        super().__init__()
        self.weight, self.bias, self.eps = nn.Parameter(torch.ones(c)), nn.Parameter(torch.zeros(c)), eps

    def forward(self, x):
        u = x.mean(1, keepdim=True)
        s = (x - u).pow(2).mean(1, keepdim=True)
        x = (x - u) / torch.sqrt(s + self.eps)
        return self.weight[:, None, None] * x + self.bias[:, None, None]


class SamImageEncoder(nn.Module):
    """SAM's ViT: patch-16 embedding, absolute position embedding, blocks
    (windowed attention except the global ones), conv neck to out_chans."""

    def __init__(self, img=128, dim=32, depth=2, heads=2, out_chans=32, window=4, global_blocks=(1,)):
        super().__init__()
        self.patch_embed = nn.Conv2d(3, dim, 16, 16)
        self.grid = img // 16
        self.pos_embed = nn.Parameter(torch.randn(1, self.grid, self.grid, dim) * 0.02)
        self.blocks = nn.ModuleList([VitBlock(dim, heads) for _ in range(depth)])
        self.window = [0 if i in global_blocks else window for i in range(depth)]
        self.neck = nn.Sequential(nn.Conv2d(dim, out_chans, 1, bias=False), LayerNorm2d(out_chans),
                                  nn.Conv2d(out_chans, out_chans, 3, padding=1, bias=False), LayerNorm2d(out_chans))

    def forward(self, x):
        x = self.patch_embed(x).permute(0, 2, 3, 1) + self.pos_embed
        b, h, w, c = x.shape
        for blk, win in zip(self.blocks, self.window):
            if win:
                t = x.reshape(b, h // win, win, w // win, win, c).permute(0, 1, 3, 2, 4, 5).reshape(-1, win * win, c)
                t = blk(t).reshape(b, h // win, w // win, win, win, c).permute(0, 1, 3, 2, 4, 5)
                x = t.reshape(b, h, w, c)
            else:
                x = blk(x.reshape(b, h * w, c)).reshape(b, h, w, c)
        return self.neck(x.permute(0, 3, 1, 2))


class PositionEmbeddingRandom(nn.Module):
    def __init__(self, feats):
        super().__init__()
        self.register_buffer("gauss", torch.randn(2, feats))

    def encode(self, coords):  # coords in [0, 1]
        coords = (2 * coords - 1) @ self.gauss * (2 * math.pi)
        return torch.cat([torch.sin(coords), torch.cos(coords)], -1)

    def grid(self, h: int, w: int):
        y = (torch.arange(h, dtype=torch.float32) + 0.5) / h
        x = (torch.arange(w, dtype=torch.float32) + 0.5) / w
        yy, xx = torch.meshgrid(y, x, indexing="ij")
        return self.encode(torch.stack([xx, yy], -1)).permute(2, 0, 1)


class AttentionQKV(nn.Module):
    def __init__(self, dim, heads, down=1):
        super().__init__()
        inner = dim // down
        self.heads = heads
        self.q, self.k, self.v = nn.Linear(dim, inner), nn.Linear(dim, inner), nn.Linear(dim, inner)
        self.out = nn.Linear(inner, dim)

    def forward(self, q, k, v):
        q, k, v = self.q(q), self.k(k), self.v(v)
        b, n, c = q.shape
        sep = lambda t: t.reshape(b, t.shape[1], self.heads, c // self.heads).transpose(1, 2)
        q, k, v = sep(q), sep(k), sep(v)
        attn = q @ k.permute(0, 1, 3, 2) / math.sqrt(c // self.heads)  # the op OpenCV fusion drops
        x = (attn.softmax(-1) @ v).transpose(1, 2).reshape(b, n, c)
        return self.out(x)


class TwoWayBlock(nn.Module):
    def __init__(self, dim, heads, skip_first_pe):
        super().__init__()
        self.self_attn, self.norm1 = AttentionQKV(dim, heads), nn.LayerNorm(dim)
        self.cross_t2i, self.norm2 = AttentionQKV(dim, heads, 2), nn.LayerNorm(dim)
        self.mlp, self.norm3 = nn.Sequential(nn.Linear(dim, 2 * dim), nn.ReLU(), nn.Linear(2 * dim, dim)), nn.LayerNorm(dim)
        self.cross_i2t, self.norm4 = AttentionQKV(dim, heads, 2), nn.LayerNorm(dim)
        self.skip_first_pe = skip_first_pe

    def forward(self, q, k, qpe, kpe):
        if self.skip_first_pe:
            q = self.self_attn(q, q, q)
        else:
            t = q + qpe
            q = q + self.self_attn(t, t, q)
        q = self.norm1(q)
        q = self.norm2(q + self.cross_t2i(q + qpe, k + kpe, k))
        q = self.norm3(q + self.mlp(q))
        k = self.norm4(k + self.cross_i2t(k + kpe, q + qpe, q))
        return q, k


class SamMaskDecoder(nn.Module):
    """SAM's prompt encoder (random-Fourier box corners with learned corner
    embeddings, a learned no-mask dense embedding) and mask decoder (IoU and
    mask tokens, a two-way transformer, upscaling by 4 with transposed
    convolutions, hypernetwork MLPs per mask token, an IoU head), with the
    official ONNX decoder's point interface: coords in the 1024-style input
    frame, labels 2/3 for box corners. Returns 3 multimask logits at 4x the
    embedding grid and their predicted IoUs."""

    def __init__(self, img=128, dim=32, heads=2, depth=2, masks=3):
        super().__init__()
        self.img = img
        self.pe = PositionEmbeddingRandom(dim // 2)
        self.point_embeddings = nn.Parameter(torch.randn(4, dim))  # neg, pos, box tl, box br
        self.not_a_point = nn.Parameter(torch.randn(1, dim))
        self.no_mask = nn.Parameter(torch.randn(1, dim))
        self.iou_token, self.mask_tokens = nn.Parameter(torch.randn(1, dim)), nn.Parameter(torch.randn(masks + 1, dim))
        self.layers = nn.ModuleList([TwoWayBlock(dim, heads, i == 0) for i in range(depth)])
        self.final_attn, self.norm_final = AttentionQKV(dim, heads, 2), nn.LayerNorm(dim)
        self.up1, self.up_norm, self.up2 = nn.ConvTranspose2d(dim, dim // 4, 2, 2), LayerNorm2d(dim // 4), nn.ConvTranspose2d(dim // 4, dim // 8, 2, 2)
        self.hyper = nn.ModuleList([nn.Sequential(nn.Linear(dim, dim), nn.ReLU(), nn.Linear(dim, dim // 8)) for _ in range(masks + 1)])
        self.iou_head = nn.Sequential(nn.Linear(dim, dim), nn.ReLU(), nn.Linear(dim, masks + 1))

    def forward(self, image_embeddings, point_coords, point_labels):
        b, c, h, w = image_embeddings.shape
        coords = (point_coords + 0.5) / self.img
        sparse = self.pe.encode(coords)
        lab = point_labels.unsqueeze(-1)
        sparse = sparse * (lab != -1) + self.not_a_point * (lab == -1)
        for i in range(4):
            sparse = sparse + self.point_embeddings[i] * (lab == i)
        tokens = torch.cat([self.iou_token, self.mask_tokens], 0).unsqueeze(0).expand(b, -1, -1)
        tokens = torch.cat([tokens, sparse], 1)
        src = (image_embeddings + self.no_mask.reshape(1, c, 1, 1)).flatten(2).permute(0, 2, 1)
        pos = self.pe.grid(h, w).unsqueeze(0).flatten(2).permute(0, 2, 1)
        q, k = tokens, src
        for layer in self.layers:
            q, k = layer(q, k, tokens, pos)
        q = self.norm_final(q + self.final_attn(q + tokens, k + pos, k))
        up = k.transpose(1, 2).reshape(b, c, h, w)
        up = F.gelu(self.up2(F.gelu(self.up_norm(self.up1(up)))))
        hyper = torch.stack([mlp(q[:, 1 + i]) for i, mlp in enumerate(self.hyper)], 1)
        bb, cc, hh, ww = up.shape
        masks = (hyper @ up.reshape(bb, cc, hh * ww)).reshape(bb, -1, hh, ww)
        iou = self.iou_head(q[:, 0])
        return masks[:, 1:], iou[:, 1:]


# ------------------------------------------------------------------- LaMa
class FourierUnit(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv, self.bn = nn.Conv2d(cin * 2, cout * 2, 1, bias=False), nn.BatchNorm2d(cout * 2)

    def forward(self, x):
        b, c, h, w = x.shape
        f = torch.fft.rfftn(x, dim=(-2, -1), norm="ortho")
        f = torch.stack([f.real, f.imag], -1).permute(0, 1, 4, 2, 3).reshape(b, c * 2, h, w // 2 + 1)
        f = F.relu(self.bn(self.conv(f)))
        f = f.reshape(b, -1, 2, h, w // 2 + 1).permute(0, 1, 3, 4, 2)
        return torch.fft.irfftn(torch.complex(f[..., 0], f[..., 1]), s=(h, w), dim=(-2, -1), norm="ortho")


class SpectralTransform(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv1 = nn.Sequential(nn.Conv2d(cin, cout // 2, 1, bias=False), nn.BatchNorm2d(cout // 2), nn.ReLU())
        self.fu = FourierUnit(cout // 2, cout // 2)
        self.conv2 = nn.Conv2d(cout // 2, cout, 1, bias=False)

    def forward(self, x):
        x = self.conv1(x)
        return self.conv2(x + self.fu(x))


class FFC(nn.Module):
    """Fast Fourier Convolution: local and global channel groups, l->l, l->g,
    g->l convolutions and a spectral g->g transform (ratio 0.75 global)."""

    def __init__(self, cin, cout, k, ratio=0.75, pad=0, stride=1):
        super().__init__()
        gi, go = int(cin * ratio), int(cout * ratio)
        li, lo = cin - gi, cout - go
        self.gi = gi
        conv = lambda a, b: nn.Conv2d(a, b, k, stride, pad, padding_mode="reflect", bias=False) if a and b else None
        self.l2l, self.l2g, self.g2l = conv(li, lo), conv(li, go), conv(gi, lo)
        self.g2g = SpectralTransform(gi, go) if gi and go else None
        self.bn_l, self.bn_g = nn.BatchNorm2d(lo), nn.BatchNorm2d(go)

    def forward(self, xl, xg):
        yl = self.l2l(xl) + self.g2l(xg)
        yg = self.l2g(xl) + self.g2g(xg)
        return F.relu(self.bn_l(yl)), F.relu(self.bn_g(yg))


class FFCResBlock(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.conv1, self.conv2 = FFC(c, c, 3, pad=1), FFC(c, c, 3, pad=1)

    def forward(self, xl, xg):
        yl, yg = self.conv2(*self.conv1(xl, xg))
        return xl + yl, xg + yg


class LaMa(nn.Module):
    """big-lama's generator and its TorchScript contract: forward(image
    1x3xHxW RGB in [0, 1], mask 1x1xHxW 1 = hole) -> 1x3xHxW in [0, 1];
    H and W multiples of 8 (three stride-2 stages). Reflect-padded 7x7 stem,
    3 downsamplings, FFC residual blocks, 3 transposed-conv upsamplings,
    7x7 head, sigmoid."""

    def __init__(self, ngf=8, blocks=2):
        super().__init__()
        self.stem = nn.Sequential(nn.ReflectionPad2d(3), nn.Conv2d(4, ngf, 7), nn.BatchNorm2d(ngf), nn.ReLU())
        down = []
        for i in range(3):
            down += [nn.Conv2d(ngf * 2 ** i, ngf * 2 ** (i + 1), 3, 2, 1), nn.BatchNorm2d(ngf * 2 ** (i + 1)), nn.ReLU()]
        self.down = nn.Sequential(*down)
        c = ngf * 8
        self.gc = int(c * 0.75)
        self.blocks = nn.ModuleList([FFCResBlock(c) for _ in range(blocks)])
        up = []
        for i in range(3, 0, -1):
            up += [nn.ConvTranspose2d(ngf * 2 ** i, ngf * 2 ** (i - 1), 3, 2, 1, output_padding=1),
                   nn.BatchNorm2d(ngf * 2 ** (i - 1)), nn.ReLU()]
        self.up = nn.Sequential(*up)
        self.head = nn.Sequential(nn.ReflectionPad2d(3), nn.Conv2d(ngf, 3, 7))

    def forward(self, image, mask):
        x = torch.cat([image * (1 - mask), mask], 1)
        x = self.down(self.stem(x))
        xl, xg = x[:, :-self.gc], x[:, -self.gc:]
        for blk in self.blocks:
            xl, xg = blk(xl, xg)
        out = torch.sigmoid(self.head(self.up(torch.cat([xl, xg], 1))))
        return out


# ----------------------------------------------------------------- helpers
def randomize_bn(model, gen):
    """Random running statistics, so BatchNorm is not the identity."""
    for m in model.modules():
        if isinstance(m, nn.BatchNorm2d):
            m.running_mean.copy_(torch.randn(m.num_features, generator=gen) * 0.1)
            m.running_var.copy_(torch.rand(m.num_features, generator=gen) + 0.5)


def save_tensor(path, t):
    a = t.detach().contiguous().numpy()
    a.astype("<f4").tofile(path + ".bin")
    with open(path + ".shape.json", "w") as f:
        json.dump(list(a.shape), f)


def fixed_image(w, h, seed):
    """An 8-bit RGB test image: smooth gradients plus seeded noise."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.stack([xx * 255 // max(w - 1, 1), yy * 255 // max(h - 1, 1), (xx + yy) * 127 // max(w + h - 2, 1)], -1)
    img = np.clip(img + rng.integers(-30, 31, img.shape), 0, 255).astype(np.uint8)
    return img


def write_png_rgb(path, rgb):
    # cv2 is not a dependency of the generator; write the PNG with zlib.
    import struct
    import zlib
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def normalize(rgb, mean, std):
    x = torch.from_numpy(rgb.astype(np.float32) / 255).permute(2, 0, 1).unsqueeze(0)
    return (x - torch.tensor(mean).reshape(1, 3, 1, 1)) / torch.tensor(std).reshape(1, 3, 1, 1)


def trace(model, inputs, path):
    model.eval()
    with torch.no_grad():
        traced = torch.jit.trace(model, inputs, check_trace=False)
    traced.save(path)
    return torch.jit.load(path)


def write_card(path, card):
    with open(path, "w") as f:
        json.dump(card, f, indent=2)
        f.write("\n")


# ------------------------------------------------------------ test models
def make_depth(out):
    torch.manual_seed(1)
    model = DepthAnythingV2(max_depth=10.0)
    rgb = fixed_image(98, 98, 1)
    write_png_rgb(os.path.join(out, "depth_input.png"), rgb)
    x = normalize(rgb, IMAGENET_MEAN, IMAGENET_STD)
    m = trace(model, (x,), os.path.join(out, "depth_anything_v2_tiny.pt"))
    with torch.no_grad():
        save_tensor(os.path.join(out, "depth_anything_v2_tiny.out"), m(x))
    write_card(os.path.join(out, "depth_anything_v2_tiny.json"), {
        "model": "depth_anything_v2_tiny.pt", "input_width": 98, "input_height": 98,
        "resize": "keep_aspect", "multiple_of": 14, "mean": IMAGENET_MEAN, "std": IMAGENET_STD,
        "output": {"kind": "metric_depth", "units": "m"}})


def make_fov(out):
    torch.manual_seed(2)
    model = ResNetFov()
    randomize_bn(model, torch.Generator().manual_seed(2))
    rgb = fixed_image(64, 64, 2)
    write_png_rgb(os.path.join(out, "fov_input.png"), rgb)
    x = normalize(rgb, IMAGENET_MEAN, IMAGENET_STD)
    m = trace(model, (x,), os.path.join(out, "resnet_fov_tiny.pt"))
    with torch.no_grad():
        save_tensor(os.path.join(out, "resnet_fov_tiny.out"), m(x))
    write_card(os.path.join(out, "resnet_fov_tiny.json"), {
        "model": "resnet_fov_tiny.pt", "input_width": 64, "input_height": 64,
        "mean": IMAGENET_MEAN, "std": IMAGENET_STD, "output": {"kind": "fov_v", "units": "deg"}})


def sam_models(img, enc_dim, enc_depth, heads, out_chans, window, global_blocks, dec_dim):
    return (SamImageEncoder(img, enc_dim, enc_depth, heads, out_chans, window, global_blocks),
            SamMaskDecoder(img, dec_dim, heads))


def make_sam(out):
    torch.manual_seed(3)
    enc, dec = sam_models(128, 32, 2, 2, 32, 4, (1,), 32)
    # A non-square image: the long side fills the 128 input, the rest is zero padding.
    rgb = fixed_image(128, 96, 3)
    write_png_rgb(os.path.join(out, "sam_input.png"), rgb)
    x = normalize(rgb, SAM_MEAN, SAM_STD)
    x = F.pad(x, (0, 0, 0, 32))
    encm = trace(enc, (x,), os.path.join(out, "sam_tiny_encoder.pt"))
    with torch.no_grad():
        emb = encm(x)
    box = torch.tensor([[[30.0, 20.0], [90.0, 70.0]]])  # xyxy corners in input pixels (= image pixels here)
    labels = torch.tensor([[2.0, 3.0]])
    decm = trace(dec, (emb, box, labels), os.path.join(out, "sam_tiny_decoder.pt"))
    with torch.no_grad():
        masks, iou = decm(emb, box, labels)
    save_tensor(os.path.join(out, "sam_tiny.embeddings"), emb)
    save_tensor(os.path.join(out, "sam_tiny.masks"), masks)
    save_tensor(os.path.join(out, "sam_tiny.iou"), iou)
    write_card(os.path.join(out, "sam_tiny.json"), {
        "model": "sam_tiny_encoder.pt", "input_width": 128, "input_height": 128,
        "resize": "long_side_pad", "mean": SAM_MEAN, "std": SAM_STD, "outputs": ["image_embeddings"],
        "decoder": {"model": "sam_tiny_decoder.pt", "inputs": ["image_embeddings", "point_coords", "point_labels"],
                    "outputs": ["masks", "iou_predictions"]},
        "box_input_name": "point_coords", "box_format": "corners", "box_labels_name": "point_labels",
        "output": {"kind": "mask", "masks_name": "masks", "select_by": "iou_predictions"}})


def make_lama(out):
    torch.manual_seed(4)
    model = LaMa()
    randomize_bn(model, torch.Generator().manual_seed(4))
    rgb = fixed_image(64, 48, 4)
    mask = np.zeros((48, 64), np.uint8)
    mask[12:30, 20:44] = 255
    write_png_rgb(os.path.join(out, "lama_input.png"), rgb)
    write_png_rgb(os.path.join(out, "lama_mask.png"), np.repeat(mask[..., None], 3, -1))
    x = normalize(rgb, [0, 0, 0], [1, 1, 1])
    mk = torch.from_numpy((mask > 0).astype(np.float32))[None, None]
    m = trace(model, (x, mk), os.path.join(out, "lama_tiny.pt"))
    with torch.no_grad():
        save_tensor(os.path.join(out, "lama_tiny.out"), m(x, mk))
    write_card(os.path.join(out, "lama_tiny.json"), {
        "model": "lama_tiny.pt", "input_width": 64, "input_height": 64, "resize": "native", "multiple_of": 8,
        "pad": "reflect", "crop_margin": 1.0, "inputs": ["image", "mask"],
        "output": {"kind": "image", "channel_order": "rgb"}})


def make_unreadable(out):
    """What LibTorch 1.13 meets in files a newer PyTorch writes (measured:
    both fail at load): an archive format version above the 10 it reads, and
    code calling an op added later (aten::scaled_dot_product_attention, which
    PyTorch 2 models call). Made by rewriting a tiny 1.13 trace, plus a
    torch.save'd state_dict, which is not a TorchScript archive at all."""
    import io
    import zipfile
    torch.manual_seed(5)
    buf = io.BytesIO()
    torch.jit.save(torch.jit.trace(nn.Sequential(nn.Conv2d(3, 1, 1), nn.Sigmoid()).eval(), torch.zeros(1, 3, 4, 4)), buf)

    def rewrite(name, edit):
        zin = zipfile.ZipFile(io.BytesIO(buf.getvalue()))
        with zipfile.ZipFile(os.path.join(out, name), "w", zipfile.ZIP_STORED) as zout:
            for info in zin.infolist():
                zout.writestr(info, edit(info.filename, zin.read(info.filename)))

    rewrite("newer_format.pt", lambda n, d: b"11\n" if n.endswith("/version") and "/.data/" not in n else d)
    def newer_op(name, data):
        if not name.endswith("code/__torch__/torch/nn/modules/activation.py"):
            return data
        assert b"torch.sigmoid(argument_1)" in data
        return data.replace(b"torch.sigmoid(argument_1)",
                            b"torch.scaled_dot_product_attention(argument_1, argument_1, argument_1)")

    rewrite("newer_op.pt", newer_op)
    torch.save(nn.Conv2d(3, 1, 1).state_dict(), os.path.join(out, "state_dict.pt"))


# ---------------------------------------------------- full-size bench shapes
def make_full(out):
    """DA-V2-small (ViT-S/14: 384 wide, 12 blocks, 6 heads; DPT 64 features),
    SAM ViT-B (768 wide, 12 blocks, windows of 14, 4 global; 256-channel neck
    and decoder) at 1024, big-lama (ngf 64, 18 FFC blocks)."""
    os.makedirs(out, exist_ok=True)
    torch.manual_seed(10)
    da = DepthAnythingV2(dim=384, depth=12, heads=6, feat=64, chans=(48, 96, 192, 384))
    trace(da, (torch.zeros(1, 3, 518, 518),), os.path.join(out, "depth_anything_v2_small.pt"))
    write_card(os.path.join(out, "depth_anything_v2_small.json"), {
        "model": "depth_anything_v2_small.pt", "input_width": 518, "input_height": 518, "resize": "keep_aspect",
        "multiple_of": 14, "mean": IMAGENET_MEAN, "std": IMAGENET_STD,
        "output": {"kind": "inverse_depth", "scale": 1, "shift": 0.1}})
    enc, dec = SamImageEncoder(1024, 768, 12, 12, 256, 14, (2, 5, 8, 11)), SamMaskDecoder(1024, 256, 8)
    # Windows of 14 need the 64 grid padded to 70 in SAM; here the grid is 64, so use windows of 16.
    enc.window = [0 if i in (2, 5, 8, 11) else 16 for i in range(12)]
    x = torch.zeros(1, 3, 1024, 1024)
    encm = trace(enc, (x,), os.path.join(out, "sam_vit_b_encoder.pt"))
    with torch.no_grad():
        emb = encm(x)
    trace(dec, (emb, torch.tensor([[[100.0, 100.0], [400.0, 300.0]]]), torch.tensor([[2.0, 3.0]])),
          os.path.join(out, "sam_vit_b_decoder.pt"))
    write_card(os.path.join(out, "sam_vit_b.json"), {
        "model": "sam_vit_b_encoder.pt", "input_width": 1024, "input_height": 1024, "resize": "long_side_pad",
        "mean": SAM_MEAN, "std": SAM_STD, "outputs": ["image_embeddings"],
        "decoder": {"model": "sam_vit_b_decoder.pt", "inputs": ["image_embeddings", "point_coords", "point_labels"],
                    "outputs": ["masks", "iou_predictions"]},
        "box_input_name": "point_coords", "box_format": "corners", "box_labels_name": "point_labels",
        "output": {"kind": "mask", "masks_name": "masks", "select_by": "iou_predictions"}})
    lama = LaMa(ngf=64, blocks=18)
    trace(lama, (torch.zeros(1, 3, 512, 512), torch.zeros(1, 1, 512, 512)), os.path.join(out, "big_lama.pt"))
    write_card(os.path.join(out, "big_lama.json"), {
        "model": "big_lama.pt", "input_width": 512, "input_height": 512, "resize": "native", "multiple_of": 8,
        "pad": "reflect", "crop_margin": 1.0, "inputs": ["image", "mask"],
        "output": {"kind": "image", "channel_order": "rgb"}})


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--full", metavar="DIR", help="write the full-size bench shapes to DIR instead")
    args = ap.parse_args()
    torch.set_num_threads(1)
    if args.full:
        make_full(args.full)
        return
    os.makedirs(OUT, exist_ok=True)
    for make in (make_depth, make_fov, make_sam, make_lama, make_unreadable):
        make(OUT)
    print("wrote", os.path.normpath(OUT), file=sys.stderr)


if __name__ == "__main__":
    main()
