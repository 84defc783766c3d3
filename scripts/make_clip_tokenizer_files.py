#!/usr/bin/python3
"""Trains a small CLIP-format BPE tokenizer and writes the known token sequences its C++ test checks.

Run with Debian's interpreter and python3-regex:  /usr/bin/python3 scripts/make_clip_tokenizer_files.py
Writes src/spatialpin/models/testdata/clip_tokenizer/:
  vocab.json    token -> id in CLIP's layout: the 256 byte characters, the same with "</w>",
                one token per merge, then <|startoftext|> and <|endoftext|> (the largest id)
  merges.txt    "#version: 0.2", then one "left right" pair per line, best first
  expected.json texts (as UTF-8 hex, plus readable text) with context length, pad id and the ids
                and attention mask CLIP's algorithm gives for them
Debian packages no CLIP tokenizer (no python3-transformers, python3-ftfy), so this file is the
reference: CLIP's algorithm written out in Python on Python's own str.lower() and the regex
module's \\p{L}, \\p{N} and \\s, independent of the C++ scanner, Unicode tables and heap-based BPE.
CLIP also runs ftfy.fix_text and html.unescape first; neither is done here nor in the C++.
The same module gives make_owlvit_test_model.py its query token ids.
"""
import collections
import json
import os

import regex

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src", "spatialpin", "models", "testdata",
                   "clip_tokenizer")
START, END, EOW = "<|startoftext|>", "<|endoftext|>", "</w>"
NUM_MERGES = 300  # fewer than the corpus allows, so some corpus words stay split
PATTERN = regex.compile(r"""<\|startoftext\|>|<\|endoftext\|>|'s|'t|'re|'ve|'m|'ll|'d|[\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+""",
                        regex.IGNORECASE)

# Training text: the kind of object names and relations spatialpin sends to a detector.
CORPUS = """
A red mug stands on the wooden table next to a blue bowl. The green bottle is behind the mug,
and a small yellow cup sits to the left of the bottle. There's a white plate under the bowl;
it's round and it's larger than the cup. We've put the black keyboard in front of the monitor,
they're both on the desk. I'm looking at the orange and the apple: the apple's on the right.
You'll find a pair of scissors, a stapler and three pencils in the drawer. He'd moved the lamp.
A photo of a red square. A photo of a blue circle. A photo of a green triangle. A photo of a cat.
A photo of a dog on the sofa. Two red squares and one blue circle are on the grey background.
The robot picks up the red mug and places it in the sink. The robot pushes the box to the wall.
The chair is 45 cm from the table; the table is 1.2 m long and 0.75 m high. Room 12, shelf 3.
Objects: mug, bowl, bottle, cup, plate, keyboard, monitor, mouse, laptop, phone, book, pen,
pencil, scissors, stapler, lamp, chair, table, desk, sofa, shelf, drawer, box, can, jar, vase,
plant, pot, pan, knife, fork, spoon, towel, sponge, brush, remote, clock, cushion, bag, shoe.
Colours: red, green, blue, yellow, orange, purple, pink, brown, black, white, grey, gray.
Relations: left of, right of, in front of, behind, above, below, on top of, inside, next to,
between, near, far from, closer to the camera, farther from the camera, taller, wider, longer.
Where is the red mug? Which object is closest to the camera? How far apart are the two cups?
Is the bottle taller than the mug? Can the robot reach the bowl? What's between the plates?
""" * 3


def bytes_to_unicode():
    """CLIP's byte -> printable character map: printable Latin-1 bytes keep their code point,
    the other 68 bytes take U+0100 onwards in byte order."""
    printable = list(range(ord("!"), ord("~") + 1)) + list(range(0xA1, 0xAC + 1)) + list(range(0xAE, 0xFF + 1))
    mapping, extra = {}, 0
    for b in range(256):
        if b in printable:
            mapping[b] = chr(b)
        else:
            mapping[b] = chr(256 + extra)
            extra += 1
    return mapping


BYTE_CHAR = bytes_to_unicode()


def clean(text):
    return regex.sub(r"\s+", " ", text).strip().lower()


def pieces(text):
    return PATTERN.findall(clean(text))


def to_units(piece):
    chars = [BYTE_CHAR[b] for b in piece.encode("utf-8")]
    chars[-1] += EOW
    return chars


def train(corpus, num_merges):
    words = collections.Counter(tuple(to_units(p)) for p in pieces(corpus))
    merges = []
    for _ in range(num_merges):
        pairs = collections.Counter()
        for word, count in words.items():
            for pair in zip(word, word[1:]):
                pairs[pair] += count
        if not pairs:
            break
        best = min(pairs, key=lambda p: (-pairs[p], p))  # most frequent, ties by the pair itself
        merges.append(best)
        merged = collections.Counter()
        for word, count in words.items():
            merged[tuple(merge_pair(list(word), best))] += count
        words = merged
    return merges


def merge_pair(word, pair):
    out, i = [], 0
    while i < len(word):
        if i + 1 < len(word) and (word[i], word[i + 1]) == pair:
            out.append(word[i] + word[i + 1])
            i += 2
        else:
            out.append(word[i])
            i += 1
    return out


def build_vocab(merges):
    units = list(BYTE_CHAR.values())
    tokens = units + [u + EOW for u in units]
    for left, right in merges:
        if left + right not in tokens:
            tokens.append(left + right)
    tokens += [START, END]
    return {t: i for i, t in enumerate(tokens)}


class Tokenizer:
    """CLIP's encoder: the lowest-ranked pair is merged everywhere, again and again."""

    def __init__(self, vocab, merges):
        self.vocab = vocab
        self.rank = {pair: i for i, pair in enumerate(merges)}

    @classmethod
    def load(cls, vocab_path, merges_path):
        with open(vocab_path, encoding="utf-8") as f:
            vocab = json.load(f)
        with open(merges_path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        merges = [tuple(line.split(" ")) for line in lines[1:] if line]
        return cls(vocab, merges)

    def bpe(self, piece):
        word = to_units(piece)
        while len(word) > 1:
            pairs = set(zip(word, word[1:]))
            best = min(pairs, key=lambda p: self.rank.get(p, float("inf")))
            if best not in self.rank:
                break
            word = merge_pair(word, best)
        return [self.vocab[t] for t in word]

    def encode(self, text, context_length, pad_id=0):
        ids = [self.vocab[START]]
        for piece in pieces(text):
            ids += [self.vocab[piece]] if piece in (START, END) else self.bpe(piece)
        ids.append(self.vocab[END])
        if len(ids) > context_length:
            ids = ids[:context_length]
            ids[-1] = self.vocab[END]
        mask = [1] * len(ids) + [0] * (context_length - len(ids))
        return ids + [pad_id] * (context_length - len(ids)), mask


def cases(tok):
    end = tok.vocab[END]
    long_text = " ".join(["the red mug is left of the blue bowl and the green bottle"] * 40)
    items = [
        ("a red mug", 16, 0),
        ("A photo of a RED Mug on the table.", 16, 0),
        ("it's they're we've i'm you'll he'd don't can't what's", 32, 0),
        ("'s'''s 'S IT'S it'\u017f o'clock rock'n'roll ''", 32, 0),
        ("12 cups, 3.5 kg, 2026-12-17 at 06:05, \u0661\u0662\u0663 \uff14\uff15 x\u00b2 \u2163 \u00bd", 48, 0),
        ("hello, world!!! (what?) -- ok... #1 @home $5 <b>&amp; \U0001F600\U0001F44D\U0001F3FD", 48, 0),
        ("Caf\u00e9 na\u00efve fa\u00e7ade Stra\u00dfe \u0130stanbul \u039f\u0394\u039f\u03a3 \u03a3\u03bf\u03c6\u03af\u03b1 "
         "\u039f\u03a3. \u03a3 \u6771\u4eac\u30bf\u30ef\u30fc \u041c\u043e\u0441\u043a\u0432\u0430", 64, 0),
        ("e\u0301cole \u00c5ngstr\u00f6m \u212b \u212a", 24, 0),
        ("  \t red\n\n\u00a0 cube\u3000\u2003 \x1cball\x1c\x1d  ", 16, 0),
        ("a <|endoftext|> b <|startoftext|>c!<|endoftext|>", 24, 0),
        ("", 8, 0),
        (" \n ", 8, 0),
        ("xylophone zebra quokka", 40, 0),
        ("a photo of a green triangle", 16, end),
        ("redmugbluebowl" * 150, 40, 0),  # one long word: many merges in one piece
        (long_text, 77, 0),
        (long_text, 2, 0),
    ]
    exact = "the red mug is left of the blue bowl"
    n = len(tok.encode(exact, 1000)[1]) - tok.encode(exact, 1000)[1].count(0)
    items += [(exact, n, 0), (exact, n - 1, 0), (exact, n + 1, 7)]
    out = [(t.encode("utf-8"), c, p) for t, c, p in items]
    out.append((b"red \xff mug \xe2\x82 \xed\xa0\x80 ok \xf0\x9f\x98", 24, 0))
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    merges = train(CORPUS, NUM_MERGES)
    vocab = build_vocab(merges)
    vocab_path, merges_path = os.path.join(OUT, "vocab.json"), os.path.join(OUT, "merges.txt")
    with open(vocab_path, "w", encoding="utf-8") as f:
        json.dump(vocab, f, ensure_ascii=False)
    with open(merges_path, "w", encoding="utf-8") as f:
        f.write("#version: 0.2\n" + "".join("%s %s\n" % m for m in merges))
    tok = Tokenizer.load(vocab_path, merges_path)
    expected = []
    for data, context_length, pad_id in cases(tok):
        text = data.decode("utf-8", errors="replace")
        ids, mask = tok.encode(text, context_length, pad_id)
        case = {"hex": data.hex(), "context_length": context_length, "pad_id": pad_id, "ids": ids,
                "attention_mask": mask}
        if len(data) <= 200:
            case = {"text": text, **case}
        expected.append(case)
    with open(os.path.join(OUT, "expected.json"), "w", encoding="utf-8") as f:
        f.write('{"vocab": "vocab.json", "merges": "merges.txt", "cases": [\n%s\n]}\n'
                % ",\n".join(json.dumps(c, ensure_ascii=False) for c in expected))
    print("wrote %s: %d merges, %d tokens, %d cases" % (OUT, len(merges), len(vocab), len(expected)))


if __name__ == "__main__":
    main()
