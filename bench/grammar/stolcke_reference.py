"""A reference implementation of Stolcke's probabilistic Earley parser (Computational Linguistics
21(2), 1995) in Python and numpy, written from the paper as an independent peer for
compare_stolcke.py: the next-word distribution after every prefix of every sentence of a corpus.

    /usr/bin/python3 stolcke_reference.py GRAMMAR CORPUS OUT.csv

GRAMMAR: a PCFG, one rule a line, `A -> B 'c' D [p]` (OpenBottle's earley_parser_input.txt), the
first rule's left side the start symbol. CORPUS: one sentence a line, words separated by spaces.
OUT.csv has the columns of `grammar.predict_corpus`. Rules without a right side are not handled
(neither grammar has them)."""
import re
import sys
from collections import defaultdict

import numpy as np


def read_pcfg(path):
    rules = []
    for line in open(path):
        line = line.strip()
        if not line:
            continue
        m = re.fullmatch(r"(\S+)\s*->\s*(.*?)\s*\[([^\]]+)\]", line)
        if not m:
            sys.exit(f"{path}: not a rule: {line}")
        rhs = tuple(("t", s[1:-1]) if s.startswith("'") else ("n", s) for s in m.group(2).split())
        rules.append((m.group(1), rhs, float(m.group(3))))
    return rules


class Grammar:
    def __init__(self, rules):
        self.start = rules[0][0]
        self.nonterminals = sorted({lhs for lhs, _, _ in rules} | {s for _, rhs, _ in rules for k, s in rhs if k == "n"})
        self.index = {n: i for i, n in enumerate(self.nonterminals)}
        self.terminals = []
        for _, rhs, _ in rules:
            for k, s in rhs:
                if k == "t" and s not in self.terminals:
                    self.terminals.append(s)
        self.rules = [(self.index[lhs], tuple((k, self.index[s] if k == "n" else s) for k, s in rhs), p) for lhs, rhs, p in rules]
        self.by_lhs = defaultdict(list)
        for r, (lhs, _, _) in enumerate(self.rules):
            self.by_lhs[lhs].append(r)
        n = len(self.nonterminals)
        # P_L[X, Y]: X -> Y ... (the left-corner relation); P_U[X, Y]: X -> Y (unit rules).
        p_left, p_unit = np.zeros((n, n)), np.zeros((n, n))
        for lhs, rhs, p in self.rules:
            if rhs[0][0] == "n":
                p_left[lhs, rhs[0][1]] += p
                if len(rhs) == 1:
                    p_unit[lhs, rhs[0][1]] += p
        # Their reflexive transitive closures, R = (I - P)^-1 (Stolcke, sections 4.5 and 4.7).
        self.r_left = np.linalg.inv(np.eye(n) - p_left)
        self.r_unit = np.linalg.inv(np.eye(n) - p_unit)


class Chart:
    """State sets of (rule, dot, origin) -> [forward alpha, inner gamma]. Rule -1 is S' -> S."""

    def __init__(self, g):
        self.g = g
        self.sets = [{(-1, 0, 0): [1.0, 1.0]}]
        self.predict(0)

    def rhs(self, rule):
        return ((("n", self.g.index[self.g.start]),) if rule < 0 else self.g.rules[rule][1])

    def predict(self, k):
        g, states = self.g, self.sets[k]
        # Forward mass reaching each nonterminal Z after a dot, then spread over R_L(Z, Y) P(Y -> v).
        after_dot = np.zeros(len(g.nonterminals))
        for (rule, dot, _), (alpha, _) in states.items():
            rhs = self.rhs(rule)
            if dot < len(rhs) and rhs[dot][0] == "n":
                after_dot[rhs[dot][1]] += alpha
        reach = after_dot @ g.r_left
        for y in np.nonzero(reach)[0]:
            for r in g.by_lhs[y]:
                p = g.rules[r][2]
                st = states.setdefault((r, 0, k), [0.0, p])
                st[0] += reach[y] * p

    def scan(self, word):
        k = len(self.sets) - 1
        scanned = {}
        for (rule, dot, origin), (alpha, gamma) in self.sets[k].items():
            rhs = self.rhs(rule)
            if dot < len(rhs) and rhs[dot] == ("t", word):
                scanned[(rule, dot + 1, origin)] = [alpha, gamma]
        self.sets.append(scanned)
        self.complete(k + 1)
        self.predict(k + 1)

    def complete(self, k):
        g, states = self.g, self.sets[k]
        # Complete states in order of decreasing origin, so a completion's own completions follow it.
        # Unit rules are closed over by R_U and not completed again (Stolcke, section 4.7).
        pending = sorted((key for key in states if key[1] == len(self.rhs(key[0])) and key[0] >= 0), key=lambda s: -s[2])
        done = set()
        while pending:
            key = pending.pop(0)
            if key in done:
                continue
            done.add(key)
            rule, _, j = key
            y, rhs = g.rules[rule][0], g.rules[rule][1]
            if len(rhs) == 1 and rhs[0][0] == "n":
                continue
            gamma_y = states[key][1]
            for (r2, d2, i2), (alpha, gamma) in list(self.sets[j].items()):
                rhs2 = self.rhs(r2)
                if d2 < len(rhs2) and rhs2[d2][0] == "n":
                    u = g.r_unit[rhs2[d2][1], y]
                    if u == 0:
                        continue
                    new = (r2, d2 + 1, i2)
                    st = states.setdefault(new, [0.0, 0.0])
                    st[0] += alpha * u * gamma_y
                    st[1] += gamma * u * gamma_y
                    if new[1] == len(rhs2) and new[0] >= 0 and new not in done:
                        pending.append(new)
                        pending.sort(key=lambda s: -s[2])

    def prefix_probability(self):
        k = len(self.sets) - 1
        if k == 0:
            return 1.0
        return sum(alpha for (rule, dot, _), (alpha, _) in self.sets[k].items() if dot > 0 and self.rhs(rule)[dot - 1][0] == "t")

    def sentence_probability(self):
        st = self.sets[-1].get((-1, 1, 0))
        return st[1] if st else 0.0

    def next_words(self):
        """p(w | prefix) for every terminal, and p(end | prefix)."""
        k = len(self.sets) - 1
        total = self.prefix_probability()
        mass = defaultdict(float)
        for (rule, dot, _), (alpha, _) in self.sets[k].items():
            rhs = self.rhs(rule)
            if dot < len(rhs) and rhs[dot][0] == "t":
                mass[rhs[dot][1]] += alpha
        return {w: mass[w] / total for w in self.g.terminals}, self.sentence_probability() / total


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    g = Grammar(read_pcfg(sys.argv[1]))
    sentences = [line.split() for line in open(sys.argv[2]) if line.strip()]
    out = open(sys.argv[3], "w")
    out.write(",".join(["sentence", "length", "actual", "p_actual", "predicted"] + [f"p({t})" for t in g.terminals] + ["p(end)"]) + "\n")
    for s, words in enumerate(sentences):
        chart = Chart(g)
        for k in range(len(words) + 1):
            nxt, end = chart.next_words()
            actual = "end" if k == len(words) else words[k]
            pa = end if actual == "end" else nxt.get(actual, 0.0)
            best = max(g.terminals, key=lambda t: nxt[t])
            predicted = best if nxt[best] > end else "end"
            out.write(",".join([str(s), str(k), actual, repr(pa), predicted] + [repr(nxt[t]) for t in g.terminals] + [repr(end)]) + "\n")
            if pa == 0 or actual == "end":
                break
            chart.scan(actual)


if __name__ == "__main__":
    main()
