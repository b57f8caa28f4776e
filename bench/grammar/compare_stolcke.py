"""Referee for the top-down term's parser: pipe's Earley parser against stolcke_reference.py (Stolcke's
algorithm in Python and numpy), both as whole processes on the same grammar and corpus files.

    /usr/bin/python3 bench/grammar/compare_stolcke.py build/bin/pipe [--sentences 6500] [--repeats 5]

The corpus is sampled from the grammar (seeded), written once, and read by both sides: pipe runs
bench/grammar/predict_corpus.yaml (`pipe run --no-cache`: loading the grammar and the corpus, the
next-action distribution after every prefix, the table written, the run's report), the reference
writes the same table. The runs interleave (pipe, reference, pipe, ...); the tables must agree
to 1e-9 in every probability and in every predicted word. Prints the medians, their ratio and
the machine's load."""
import argparse
import csv
import os
import random
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from referee import peer_environment, timed  # noqa: E402
from stolcke_reference import read_pcfg  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
default_grammar = os.path.join(here, "..", "..", "..", "shared", "data", "openbottle", "grammar", "earley_parser_input.txt")


def sample_corpus(rules, count, seed, max_length=200):
    """Sentences drawn from the PCFG top-down, the first rule's left side the start."""
    by_lhs = {}
    for lhs, rhs, p in rules:
        by_lhs.setdefault(lhs, []).append((rhs, p))
    rng = random.Random(seed)
    sentences = []
    while len(sentences) < count:
        words, stack = [], [("n", rules[0][0])]
        while stack and len(words) <= max_length:
            kind, symbol = stack.pop()
            if kind == "t":
                words.append(symbol)
                continue
            options = by_lhs[symbol]
            rhs = rng.choices([r for r, _ in options], weights=[p for _, p in options])[0]
            stack.extend(reversed(rhs))
        if not stack:
            sentences.append(words)
    return sentences


def read_table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def agreement(a, b):
    """The largest difference of a probability, and the first disagreement of anything else."""
    if len(a) != len(b):
        return None, f"{len(a)} rows against {len(b)}"
    worst = 0.0
    for i, (x, y) in enumerate(zip(a, b)):
        if list(x) != list(y):
            return None, f"columns differ: {list(x)} against {list(y)}"
        for k in x:
            if k.startswith("p_") or k.startswith("p("):
                worst = max(worst, abs(float(x[k]) - float(y[k])))
            elif x[k] != y[k]:
                return None, f"row {i}, {k}: {x[k]} against {y[k]}"
    return worst, None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pipe", help="path to build/bin/pipe")
    parser.add_argument("--grammar", default=default_grammar, help="a PCFG in earley_parser_input.txt's form")
    parser.add_argument("--sentences", type=int, default=6500, help="sentences sampled from the grammar")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=5, help="runs of each side (interleaved); at least 5")
    args = parser.parse_args()
    if args.repeats < 5:
        sys.exit("--repeats: at least 5")
    env, removed = peer_environment()
    work = tempfile.mkdtemp(prefix="compare_stolcke.")
    corpus = os.path.join(work, "sentences.txt")
    sentences = sample_corpus(read_pcfg(args.grammar), args.sentences, args.seed)
    with open(corpus, "w") as f:
        f.write("".join(" ".join(s) + "\n" for s in sentences))
    words = sum(len(s) for s in sentences)
    graph = os.path.join(here, "predict_corpus.yaml")
    reference = os.path.join(here, "stolcke_reference.py")

    pipe_times, ref_times = [], []
    for i in range(args.repeats):
        out = os.path.join(work, f"run{i}")
        pipe_times.append(timed([args.pipe, "run", graph, "--no-cache", "--out", out, "--set", f"grammar.path={args.grammar}",
                                 "--set", f"corpus.path={corpus}", "-j", "1"], os.environ.copy()))
        ref_times.append(timed(["/usr/bin/python3", reference, args.grammar, corpus, os.path.join(work, f"ref{i}.csv")], env))
    worst, problem = agreement(read_table(os.path.join(work, "run0", "outputs", "predict", "predictions.csv")),
                               read_table(os.path.join(work, "ref0.csv")))
    if problem or worst > 1e-9:
        sys.exit(f"the tables disagree: {problem or f'a probability differs by {worst:.3g}'} ({work})")

    load = os.getloadavg()
    print(f"grammar {args.grammar}: {len(sentences)} sentences, {words} words, {words + len(sentences)} prefixes")
    print(f"tables agree: largest probability difference {worst:.2e}, every predicted word equal")
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; peer environment without {removed or 'nothing'}")
    for name, times in (("pipe run predict_corpus.yaml", pipe_times), ("stolcke_reference.py", ref_times)):
        print(f"{name:<30} wall {statistics.median(t[0] for t in times):8.3f} s  cpu {statistics.median(t[1] for t in times):8.3f} s"
              f"  (wall {', '.join(f'{t[0]:.3f}' for t in times)})")
    wall = statistics.median(t[0] for t in ref_times) / statistics.median(t[0] for t in pipe_times)
    cpu = statistics.median(t[1] for t in ref_times) / statistics.median(t[1] for t in pipe_times)
    print(f"pipe is {wall:.1f}x faster in wall time, {cpu:.1f}x in CPU time")


if __name__ == "__main__":
    main()
