"""vsplot card SUITE_DIR: the pages of a suite run's benchmark cards and its leaderboard.

`vsrun suite` writes SUITE_DIR/cards/<law>/card.json (the contract, docs/RESULTS.md) and the
runs' results folders in SUITE_DIR/runs/; this draws from them, for every law:
cards/<law>/card.md and card.html (one self-contained page: figures inlined as base64 PNG,
tables sortable by a few lines of inline script, nothing fetched), and SUITE_DIR/leaderboard.md
and leaderboard.html (every law per test: success rate with its interval and its paired verdict
against the best built-in law there). Numbers come from card.json alone; the figures from the
runs' episodes.csv.
"""

import argparse
import base64
import html
import io
import json
import os
import sys

BUILTIN = ["ibvs", "hvs", "2.5d", "kd", "pcsh"]


def _load_cards(folder):
    cards = {}
    root = os.path.join(folder, "cards")
    for law in sorted(os.listdir(root)):
        path = os.path.join(root, law, "card.json")
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                cards[law] = json.load(f)
    order = [b for b in BUILTIN if b in cards] + [c for c in cards if c not in BUILTIN]
    return {law: cards[law] for law in order}


def _num(x, digits=3):
    if x is None:
        return "\u2014"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}g}"


def _rate(test):
    ci = test.get("success_ci95")
    text = f"{test['success_rate']:.0%}"
    return text + (f" [{ci[0]:.0%}, {ci[1]:.0%}]" if ci else "")


def _failures(test):
    return ", ".join(f"{k} {v}" for k, v in sorted(test.get("failures", {}).items())) or "\u2014"


def _steady(test):
    if not test["steady"]:
        return "0"
    at = test.get("steady_at") or []
    where = "; ".join(f"{_num(s['magnitude'])}: {_num(s['median_final_error_px'])} px" for s in at[:4])
    more = f"; \u2026 ({len(at)} starts)" if len(at) > 4 else ""
    return f"{test['steady']} ({where}{more})"


TEST_HEAD = ["test", "task", "depth", "sigma px", "n", "success [95 % CI]", "zeroed",
             "steady (where: final error)", "failed", "failures", "median iterations",
             "iterations IQR", "max feature radius px", "camera distance m", "camera rotation deg"]


def _test_rows(card):
    rows = []
    for t in card["tests"]:
        iqr = t.get("iterations_iqr")
        rows.append([t["run"], t["task"], t["depth"], _num(t["sigma_px"]), str(t["n"]), _rate(t),
                     str(t["zeroed"]), _steady(t), str(t["failed"]), _failures(t),
                     _num(t["median_iterations"]),
                     f"{_num(iqr[0])}\u2013{_num(iqr[1])}" if iqr else "\u2014",
                     _num(t["median_max_feature_radius_px"]), _num(t["median_max_camera_distance_m"]),
                     _num(t["median_max_camera_rotation_deg"])])
    return rows


VERDICT_HEAD = ["against", "test", "metric", "pairs", "effect [95 % CI]", "p", "p (Holm)", "verdict"]


def _verdict_rows(card):
    rows = []
    for v in card["verdicts"]:
        ci = v.get("effect_ci95")
        effect = _num(v["effect"]) + (f" [{_num(ci[0])}, {_num(ci[1])}]" if ci else "")
        rows.append([v["against"], v["test"], v["metric"], str(v["n_pairs"]), effect,
                     _num(v["p_value"]), _num(v["p_adjusted"]), v["verdict"]])
    return rows


def _gain_rows(card):
    rows = []
    for run, g in card["gains"].items():
        found = g.get("found") or [g.get("source", "")] * 6
        rows.append([run, g.get("source", ""), ", ".join(_num(x, 4) for x in g.get("gains", [])),
                     ", ".join(found)])
    return rows


def _md_table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
    return out + [""]


def _figure_pngs(folder, card):
    """Success rate against the magnitude per run (true depth, each sigma): this law beside the
    built-in ones. PNG bytes with a caption."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
    law = card["law"]["name"]
    figures = []
    for spec in card["specs"]:
        path = os.path.join(folder, "runs", spec["name"], "episodes.csv")
        if not os.path.isfile(path):
            continue
        e = pd.read_csv(path, usecols=["controller", "task", "magnitude", "depth", "sigma_px", "outcome"])
        if e["task"].iloc[0] in ("random_pose", "poses"):
            continue
        e = e[e["depth"] == "true_depth"]
        sigmas = sorted(set(e["sigma_px"]))
        fig, axes = plt.subplots(1, len(sigmas), figsize=(4 * len(sigmas), 3.2), squeeze=False)
        e["success"] = e["outcome"].isin(["converged", "steady"])
        e["zeroed"] = e["outcome"] == "converged"
        for ax, s in zip(axes[0], sigmas):
            t = e[e["sigma_px"] == s]
            for c in [b for b in BUILTIN if b in set(t["controller"])] + ([law] if law not in BUILTIN else []):
                g = t[t["controller"] == c].groupby("magnitude")
                ax.plot(g["success"].mean().index, g["success"].mean().values,
                        lw=2.5 if c == law else 1, label=c, zorder=3 if c == law else 2)
                if c == law:
                    ax.plot(g["zeroed"].mean().index, g["zeroed"].mean().values, ls="--", lw=1.5,
                            color=ax.lines[-1].get_color(), label=f"{c} zeroed")
            ax.set_title(f"{spec['name']}, \u03c3 {s:g} px", fontsize=9)
            ax.set_ylim(-0.05, 1.05)
            ax.set_xlabel("magnitude")
            ax.set_ylabel("success rate")
        axes[0][-1].legend(fontsize=7, loc="lower left")
        fig.tight_layout()
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=72)
        plt.close(fig)
        figures.append((f"{spec['name']}: success (solid) and zeroed error (dashed) of {law} against "
                        "the magnitude, true depth", buf.getvalue()))
    return figures


def _md(card):
    law = card["law"]["name"]
    lines = [f"# Benchmark card: {law}", "",
             f"Suite **{card['suite']}** version {card['suite_version']} (digest "
             f"`{card['suite_digest'][:16]}`), vsbench {card['vsbench_version']} (commit "
             f"{card['vsbench_commit']}). Card digest `{card['digest']}`.", ""]
    lines += ["## Headline", ""] + [f"- {h}" for h in card["headline"]] + [""]
    lines += ["## Tests", "",
              "Success = converged or steady (the paper's rule); zeroed = converged (error below "
              "the threshold); steady = stalled above it, with where and at what error. At sigma 0 "
              "the episodes are deterministic: counts over the magnitudes, no interval.", ""]
    lines += _md_table(TEST_HEAD, _test_rows(card))
    lines += ["## Paired verdicts", "",
              "Against each other law, per test, over the same seeds. success: exact McNemar, effect "
              "= difference of success proportions (this law minus the other) with Newcombe's "
              "interval; iterations: Wilcoxon signed-rank over the pairs where both succeed, effect "
              "= median difference of iterations with the sign test's interval. p-values Holm-"
              "adjusted across the card. Deterministic tests: by count, p empty.", ""]
    lines += _md_table(VERDICT_HEAD, _verdict_rows(card))
    lines += ["## Gains", ""] + _md_table(["run", "source", "gains Tx..wz", "how each was found"],
                                          _gain_rows(card))
    lines += ["## Specs", ""] + _md_table(["run", "file", "spec sha256"],
                                          [[s["name"], s["file"], f"`{s['spec_sha256']}`"] for s in card["specs"]])
    lines += ["## Cite", "", "```bibtex", card["bibtex"].rstrip(), "```", ""]
    return "\n".join(lines)


SORT_JS = """
document.querySelectorAll('table.sortable th').forEach(function (th, i) {
  th.addEventListener('click', function () {
    var tbody = th.closest('table').tBodies[0], asc = th.dataset.asc !== '1';
    var key = function (r) { var t = r.cells[i].textContent, v = parseFloat(t); return isNaN(v) ? t : v; };
    Array.from(tbody.rows).sort(function (a, b) {
      var x = key(a), y = key(b);
      return (x < y ? -1 : x > y ? 1 : 0) * (asc ? 1 : -1);
    }).forEach(function (r) { tbody.appendChild(r); });
    th.dataset.asc = asc ? '1' : '0';
  });
});
"""

STYLE = ("body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em}"
         "table{border-collapse:collapse;font-size:12px;margin-bottom:1em}"
         "th,td{border:1px solid #ccc;padding:2px 6px}th{background:#eee;cursor:pointer}"
         "td.better{background:#d8f5d8}td.worse{background:#f8d8d8}img{max-width:100%}")


def _html_table(head, rows, verdict_col=None):
    out = ["<table class='sortable'><thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head)
           + "</tr></thead><tbody>"]
    for r in rows:
        cells = []
        for i, c in enumerate(r):
            cls = f" class='{c}'" if i == verdict_col and c in ("better", "worse") else ""
            cells.append(f"<td{cls}>{html.escape(str(c))}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out + ["</tbody></table>"])


def _page(title, body):
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>{body}<script>{SORT_JS}</script></body></html>\n")


def _html(card, figures):
    law = card["law"]["name"]
    parts = [f"<h1>Benchmark card: {html.escape(law)}</h1>",
             f"<p>Suite <b>{html.escape(card['suite'])}</b> version {card['suite_version']}, vsbench "
             f"{html.escape(card['vsbench_version'])} (commit {html.escape(card['vsbench_commit'])}). "
             f"Card digest <code>{card['digest']}</code>.</p>",
             "<h2>Headline</h2><ul>" + "".join(f"<li>{html.escape(h)}</li>" for h in card["headline"]) + "</ul>"]
    for caption, png in figures:
        parts.append(f"<figure><img alt='{html.escape(caption)}' src='data:image/png;base64,"
                     f"{base64.b64encode(png).decode('ascii')}'><figcaption>{html.escape(caption)}"
                     "</figcaption></figure>")
    parts += ["<h2>Tests</h2>", _html_table(TEST_HEAD, _test_rows(card)),
              "<h2>Paired verdicts</h2>", _html_table(VERDICT_HEAD, _verdict_rows(card), 7),
              "<h2>Gains</h2>", _html_table(["run", "source", "gains Tx..wz", "how each was found"], _gain_rows(card)),
              "<h2>Cite</h2><pre>" + html.escape(card["bibtex"]) + "</pre>"]
    return _page(f"vsbench card: {law}", "\n".join(parts))


def _leaderboard_rows(cards):
    """Per test, every law: its success with interval and its verdict against the best built-in
    law of that test (the highest success rate; the first in the paper's order on a tie)."""
    rows = []
    tests = [t["test"] for t in next(iter(cards.values()))["tests"]]
    for test in tests:
        by_law = {law: next((t for t in c["tests"] if t["test"] == test), None) for law, c in cards.items()}
        best = max((b for b in BUILTIN if by_law.get(b)), key=lambda b: by_law[b]["success_rate"], default=None)
        for law, t in by_law.items():
            if t is None:
                continue
            v = next((v for v in cards[law]["verdicts"] if v["test"] == test and v["against"] == best
                      and v["metric"] == "success"), None)
            rows.append([test, law, _rate(t), str(t["zeroed"]), str(t["steady"]), str(t["failed"]),
                         best or "\u2014", "(itself)" if law == best else (v["verdict"] if v else "\u2014")])
    return rows


LEADER_HEAD = ["test", "law", "success [95 % CI]", "zeroed", "steady", "failed", "best built-in",
               "verdict vs best built-in"]


def write(folder, quiet=True):
    cards = _load_cards(folder)
    if not cards:
        print(f"vsplot card: no cards/<law>/card.json in {folder}", file=sys.stderr)
        return 2
    for law, card in cards.items():
        out = os.path.join(folder, "cards", law)
        with open(os.path.join(out, "card.md"), "w", encoding="utf-8") as f:
            f.write(_md(card))
        with open(os.path.join(out, "card.html"), "w", encoding="utf-8") as f:
            f.write(_html(card, _figure_pngs(folder, card)))
    first = next(iter(cards.values()))
    title = f"Leaderboard: suite {first['suite']} version {first['suite_version']}"
    rows = _leaderboard_rows(cards)
    with open(os.path.join(folder, "leaderboard.md"), "w", encoding="utf-8") as f:
        f.write("\n".join([f"# {title}", "", "Every law per test: success (converged or steady) with "
                           "its 95 % interval (none at sigma 0, deterministic), and its paired verdict "
                           "on success against the best built-in law of the test (cards/<law>/card.md).",
                           ""] + _md_table(LEADER_HEAD, rows)))
    with open(os.path.join(folder, "leaderboard.html"), "w", encoding="utf-8") as f:
        f.write(_page(title, f"<h1>{html.escape(title)}</h1>" + _html_table(LEADER_HEAD, rows, 7)))
    if not quiet:
        print(f"vsplot card: {len(cards)} cards and the leaderboard in {folder}")
    return 0


def main(argv):
    p = argparse.ArgumentParser(prog="vsplot card", description=__doc__.split("\n")[0])
    p.add_argument("suite_dir")
    p.add_argument("-q", "--quiet", action="store_true")
    a = p.parse_args(argv)
    return write(a.suite_dir, a.quiet)
