#!/usr/bin/python3
"""Writes a tiny OWL-ViT (open-vocabulary detector) as TorchScript, with torch's outputs for a fixed image.

Run with Debian's interpreter and python3-torch:  /usr/bin/python3 scripts/make_owlvit_test_model.py
The architecture is Hugging Face's OwlViTForObjectDetection (a CLIP ViT image encoder and CLIP
text transformer, with OWL-ViT's box and class heads), written out here in reduced size with
seeded random weights; the forward contract is the same, so a C++ backend that runs this file
runs an official export. Writes src/spatialpin/models/testdata/torchscript/:
  owlvit_tiny.pt                 the scripted model (any number of queries)
  owlvit_tiny_image.png          the test image, SIZE x SIZE: three coloured shapes on grey
  owlvit_tiny_pixel_values.bin   that image preprocessed, float32 little-endian [1,3,SIZE,SIZE]
  owlvit_tiny_expected.json      queries, their token ids and mask, torch's logits and boxes
The query token ids come from the Python CLIP tokenizer reference in make_clip_tokenizer_files.py
with the vocab and merges it wrote (testdata/clip_tokenizer/).
"""
import json
import math
import os
import sys
from typing import Optional

import numpy as np
import torch
from PIL import Image, ImageDraw
from torch import nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_clip_tokenizer_files as clip_tokenizer  # noqa: E402

TESTDATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src", "spatialpin", "models", "testdata")
OUT = os.path.join(TESTDATA, "torchscript")
SIZE, PATCH = 128, 16          # OWL-ViT B/32: 768 and 32
WIDTH, HEADS, MLP = 64, 4, 128  # both towers; B/32: 768/512 wide, 12/8 heads
LAYERS = 2                      # B/32: 12 each
CONTEXT = 16                    # OWL-ViT's text context length
EPS = 1e-5
# CLIP's image normalisation (OwlViTImageProcessor's image_mean / image_std).
MEAN = [0.48145466, 0.4578275, 0.40821073]
STD = [0.26862954, 0.26130258, 0.27577711]
QUERIES = ["a photo of a red square", "a photo of a blue circle", "a photo of a green triangle"]
MASK_VALUE = float(torch.finfo(torch.float32).min)


def quick_gelu(x):
    return x * torch.sigmoid(1.702 * x)


class Attention(nn.Module):
    def __init__(self):
        super().__init__()
        self.heads, self.head_dim = HEADS, WIDTH // HEADS
        self.scale = self.head_dim ** -0.5
        self.q_proj, self.k_proj = nn.Linear(WIDTH, WIDTH), nn.Linear(WIDTH, WIDTH)
        self.v_proj, self.out_proj = nn.Linear(WIDTH, WIDTH), nn.Linear(WIDTH, WIDTH)

    def forward(self, x, mask: Optional[torch.Tensor]):
        b, n, w = x.shape
        q = (self.q_proj(x) * self.scale).view(b, n, self.heads, self.head_dim).transpose(1, 2)
        k = self.k_proj(x).view(b, n, self.heads, self.head_dim).transpose(1, 2)
        v = self.v_proj(x).view(b, n, self.heads, self.head_dim).transpose(1, 2)
        weights = q @ k.transpose(-1, -2)
        if mask is not None:
            weights = weights + mask
        out = (weights.softmax(dim=-1) @ v).transpose(1, 2).reshape(b, n, w)
        return self.out_proj(out)


class EncoderLayer(nn.Module):
    """CLIP's pre-norm transformer block with quick-GELU."""

    def __init__(self):
        super().__init__()
        self.layer_norm1, self.layer_norm2 = nn.LayerNorm(WIDTH, eps=EPS), nn.LayerNorm(WIDTH, eps=EPS)
        self.self_attn = Attention()
        self.fc1, self.fc2 = nn.Linear(WIDTH, MLP), nn.Linear(MLP, WIDTH)

    def forward(self, x, mask: Optional[torch.Tensor]):
        x = x + self.self_attn(self.layer_norm1(x), mask)
        return x + self.fc2(quick_gelu(self.fc1(self.layer_norm2(x))))


class VisionTransformer(nn.Module):
    def __init__(self):
        super().__init__()
        self.grid, self.width = SIZE // PATCH, WIDTH
        self.patch_embedding = nn.Conv2d(3, WIDTH, kernel_size=PATCH, stride=PATCH, bias=False)
        self.class_embedding = nn.Parameter(torch.randn(WIDTH) * WIDTH ** -0.5)
        self.position_embedding = nn.Embedding(self.grid * self.grid + 1, WIDTH)
        nn.init.normal_(self.position_embedding.weight, std=0.02)
        self.pre_layrnorm = nn.LayerNorm(WIDTH, eps=EPS)
        self.layers = nn.ModuleList([EncoderLayer() for _ in range(LAYERS)])
        self.post_layernorm = nn.LayerNorm(WIDTH, eps=EPS)

    def forward(self, pixel_values):
        patches = self.patch_embedding(pixel_values).flatten(2).transpose(1, 2)  # [B, P, W], row-major
        cls = self.class_embedding.expand(patches.shape[0], 1, self.width)
        x = torch.cat([cls, patches], dim=1) + self.position_embedding.weight.unsqueeze(0)
        x = self.pre_layrnorm(x)
        for layer in self.layers:
            x = layer(x, None)
        return x


class TextTransformer(nn.Module):
    def __init__(self, vocab_size):
        super().__init__()
        self.token_embedding = nn.Embedding(vocab_size, WIDTH)
        self.position_embedding = nn.Embedding(CONTEXT, WIDTH)
        nn.init.normal_(self.token_embedding.weight, std=0.02)
        nn.init.normal_(self.position_embedding.weight, std=0.01)
        self.layers = nn.ModuleList([EncoderLayer() for _ in range(LAYERS)])
        self.final_layer_norm = nn.LayerNorm(WIDTH, eps=EPS)
        self.mask_value = MASK_VALUE

    def forward(self, input_ids, attention_mask):
        q, n = input_ids.shape
        x = self.token_embedding(input_ids) + self.position_embedding.weight[:n].unsqueeze(0)
        # A key is hidden from a query token when it comes later (causal) or is padding.
        causal = torch.ones(n, n, dtype=torch.bool, device=input_ids.device).triu(1)
        hidden = causal.unsqueeze(0) | (attention_mask == 0).unsqueeze(1)
        mask = torch.zeros(q, n, n, device=x.device).masked_fill(hidden, self.mask_value).unsqueeze(1)
        for layer in self.layers:
            x = layer(x, mask)
        x = self.final_layer_norm(x)
        # The end token has the largest id: its output stands for the whole text.
        return x[torch.arange(q, device=x.device), input_ids.argmax(dim=-1)]


def box_bias(grid):
    """OWL-ViT's prior: each patch's box starts at the patch's (bottom-right) grid corner, one patch wide,
    in logit space so the sigmoid of the head's output plus this bias is the box."""
    xy = np.stack(np.meshgrid(np.arange(1, grid + 1), np.arange(1, grid + 1)), axis=-1).astype(np.float32) / grid
    xy = np.clip(xy.reshape(grid * grid, 2), 0.0, 1.0)
    xy_bias = np.log(xy + 1e-4) - np.log1p(-xy + 1e-4)
    size = np.full_like(xy_bias, 1.0 / grid)
    size_bias = np.log(size + 1e-4) - np.log1p(-size + 1e-4)
    return torch.from_numpy(np.concatenate([xy_bias, size_bias], axis=-1))


class OwlViTTiny(nn.Module):
    """OwlViTForObjectDetection: forward(input_ids [Q,16], pixel_values [1,3,S,S], attention_mask [Q,16])
    -> (logits [1,P,Q], pred_boxes [1,P,4] as cx, cy, w, h in [0,1])."""

    def __init__(self, vocab_size):
        super().__init__()
        self.vision_model = VisionTransformer()
        self.text_model = TextTransformer(vocab_size)
        self.text_projection = nn.Linear(WIDTH, WIDTH, bias=False)
        self.layer_norm = nn.LayerNorm(WIDTH, eps=EPS)
        # Class head: per-patch class embeddings against the query embeddings, shifted and scaled per patch.
        self.class_dense0 = nn.Linear(WIDTH, WIDTH)
        self.logit_shift = nn.Linear(WIDTH, 1)
        # Small, so that with random weights the query-dependent similarity still decides the best patch.
        nn.init.normal_(self.logit_shift.weight, std=0.002)
        nn.init.zeros_(self.logit_shift.bias)
        self.logit_scale = nn.Linear(WIDTH, 1)
        # Box head: an MLP per patch, plus the patch-position bias, through a sigmoid.
        self.box_dense0, self.box_dense1 = nn.Linear(WIDTH, WIDTH), nn.Linear(WIDTH, WIDTH)
        self.box_dense2 = nn.Linear(WIDTH, 4)
        self.register_buffer("box_bias", box_bias(SIZE // PATCH))

    def forward(self, input_ids, pixel_values, attention_mask):
        image = self.vision_model.post_layernorm(self.vision_model(pixel_values))
        # Every patch token is multiplied by the class token, then layer-normed.
        image = self.layer_norm(image[:, 1:, :] * image[:, :1, :])  # [B, P, W]
        queries = self.text_projection(self.text_model(input_ids, attention_mask))  # [Q, W]
        batch = image.shape[0]
        queries = queries.reshape(batch, queries.shape[0] // batch, queries.shape[-1])
        query_mask = input_ids.reshape(batch, -1, input_ids.shape[-1])[..., 0] > 0

        class_embeds = self.class_dense0(image)
        class_embeds = class_embeds / (torch.linalg.norm(class_embeds, dim=-1, keepdim=True) + 1e-6)
        queries = queries / (torch.linalg.norm(queries, dim=-1, keepdim=True) + 1e-6)
        logits = class_embeds @ queries.transpose(1, 2)  # [B, P, Q]
        scale = nn.functional.elu(self.logit_scale(image)) + 1
        logits = (logits + self.logit_shift(image)) * scale
        # Queries that are all padding (first token 0) never match.
        logits = torch.where(query_mask.unsqueeze(1), logits, torch.full_like(logits, -1e6))

        boxes = self.box_dense2(nn.functional.gelu(self.box_dense1(nn.functional.gelu(self.box_dense0(image)))))
        boxes = torch.sigmoid(boxes + self.box_bias)
        return logits, boxes


def test_image():
    image = Image.new("RGB", (SIZE, SIZE), (128, 128, 128))
    draw = ImageDraw.Draw(image)
    draw.rectangle([12, 14, 52, 54], fill=(220, 30, 30))              # red square, top left
    draw.ellipse([72, 20, 116, 64], fill=(30, 60, 220))               # blue circle, top right
    draw.polygon([(40, 118), (64, 72), (88, 118)], fill=(30, 180, 50))  # green triangle, bottom middle
    return image


def pixel_values(image):
    x = np.asarray(image, dtype=np.float32) / 255.0
    x = (x - np.array(MEAN, np.float32)) / np.array(STD, np.float32)
    return torch.from_numpy(x.transpose(2, 0, 1).copy()).unsqueeze(0)


def rounded(t):
    return [float("%.9g" % v) for v in t.detach().reshape(-1).tolist()]


def main():
    torch.manual_seed(13)
    tok_dir = os.path.join(TESTDATA, "clip_tokenizer")
    tok = clip_tokenizer.Tokenizer.load(os.path.join(tok_dir, "vocab.json"), os.path.join(tok_dir, "merges.txt"))
    encoded = [tok.encode(q, CONTEXT, 0) for q in QUERIES]
    input_ids = torch.tensor([e[0] for e in encoded], dtype=torch.int64)
    attention_mask = torch.tensor([e[1] for e in encoded], dtype=torch.int64)
    assert int(input_ids.max()) == tok.vocab[clip_tokenizer.END] == len(tok.vocab) - 1

    model = OwlViTTiny(len(tok.vocab)).eval()
    image = test_image()
    pixels = pixel_values(image)
    with torch.no_grad():
        logits, boxes = model(input_ids, pixels, attention_mask)
        scripted = torch.jit.script(model)
        os.makedirs(OUT, exist_ok=True)
        model_path = os.path.join(OUT, "owlvit_tiny.pt")
        scripted.save(model_path)
        loaded = torch.jit.load(model_path)
        # The saved file gives torch's outputs exactly, for these queries and for a subset of them.
        l2, b2 = loaded(input_ids, pixels, attention_mask)
        assert torch.equal(l2, logits) and torch.equal(b2, boxes)
        l1, _ = loaded(input_ids[1:], pixels, attention_mask[1:])
        assert torch.allclose(l1, logits[:, :, 1:], atol=1e-6)
    assert logits.shape == (1, (SIZE // PATCH) ** 2, len(QUERIES)) and boxes.shape == (1, (SIZE // PATCH) ** 2, 4)

    image.save(os.path.join(OUT, "owlvit_tiny_image.png"))
    with open(os.path.join(OUT, "owlvit_tiny_pixel_values.bin"), "wb") as f:
        f.write(pixels.numpy().astype("<f4").tobytes())
    best = logits[0].argmax(dim=0)
    expected = {
        "model": "owlvit_tiny.pt",
        "inputs": ["input_ids", "pixel_values", "attention_mask"],
        "outputs": ["logits", "pred_boxes"],
        "image": "owlvit_tiny_image.png",
        "image_size": SIZE, "patch_size": PATCH, "patches": (SIZE // PATCH) ** 2,
        "mean": MEAN, "std": STD,
        "vocab": "../clip_tokenizer/vocab.json", "merges": "../clip_tokenizer/merges.txt",
        "context_length": CONTEXT, "pad_id": 0,
        "queries": QUERIES,
        "input_ids": input_ids.tolist(), "attention_mask": attention_mask.tolist(),
        "pixel_values": {"file": "owlvit_tiny_pixel_values.bin", "dtype": "float32 little-endian",
                         "shape": list(pixels.shape)},
        "logits": {"shape": list(logits.shape), "values": rounded(logits)},
        "pred_boxes": {"shape": list(boxes.shape), "format": "cx, cy, w, h normalised to [0,1]",
                       "values": rounded(boxes)},
        "best_patch_per_query": best.tolist(),
    }
    with open(os.path.join(OUT, "owlvit_tiny_expected.json"), "w", encoding="utf-8") as f:
        json.dump(expected, f, indent=1)
    params = sum(p.numel() for p in model.parameters())
    print("wrote %s: %d parameters, %d bytes; best patch per query %s"
          % (model_path, params, os.path.getsize(model_path), best.tolist()))


if __name__ == "__main__":
    # TorchScript writes a module's constants in set order: fix the string hash so reruns give the same file.
    if os.environ.get("PYTHONHASHSEED") != "0":
        os.execve(sys.executable, [sys.executable] + sys.argv, {**os.environ, "PYTHONHASHSEED": "0"})
    main()
