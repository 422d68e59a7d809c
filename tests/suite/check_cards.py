"""What the quick suite's cards must say (tests/suite/suite_quick.sh): the contract's keys, the
pages, and verdicts that docs/REPRODUCTION.md reproduces.

    check_cards.py SUITE_DIR
"""

import json
import os
import sys

CARD_KEYS = {"suite", "suite_version", "vsbench_version", "digest", "law", "gains", "tests",
             "verdicts", "headline"}
TEST_KEYS = {"task", "depth", "sigma_px", "n", "success_rate", "success_ci95", "zeroed", "steady",
             "failed", "median_iterations"}
VERDICT_KEYS = {"against", "test", "metric", "p_value", "p_adjusted", "effect", "effect_ci95",
                "verdict"}
LAWS = ["ibvs", "hvs", "2.5d", "kd", "pcsh", "mine"]
TASK1 = "quick_optical_axis_rotation"


def load(folder, law):
    with open(os.path.join(folder, "cards", law, "card.json"), encoding="utf-8") as f:
        return json.load(f)


def test_of(card, run, depth, sigma):
    tid = f"{run}:{depth}:sigma_px={sigma}"
    found = [t for t in card["tests"] if t["test"] == tid]
    assert len(found) == 1, (tid, [t["test"] for t in card["tests"]][:5])
    return found[0]


def verdict(card, against, run, depth, sigma, metric="success"):
    tid = f"{run}:{depth}:sigma_px={sigma}"
    found = [v for v in card["verdicts"]
             if v["against"] == against and v["test"] == tid and v["metric"] == metric]
    assert len(found) == 1, (against, tid, metric)
    return found[0]


def check_contract(folder, cards):
    for law, card in cards.items():
        assert CARD_KEYS <= set(card), (law, CARD_KEYS - set(card))
        assert card["suite"] == "quick" and card["suite_version"] == 1 and card["law"]["name"] == law
        assert card["headline"] and all(isinstance(h, str) for h in card["headline"])
        assert card["digest"] in card["bibtex"]
        # 4 tasks x 3 depths x 3 sigmas and the random starts at 3 sigmas.
        assert len(card["tests"]) == 4 * 3 * 3 + 3, (law, len(card["tests"]))
        for t in card["tests"]:
            assert TEST_KEYS <= set(t), (law, TEST_KEYS - set(t))
            assert t["zeroed"] + t["steady"] + t["failed"] == t["n"], t
            # sigma 0 is deterministic: one episode per start, no interval, no p.
            if t["sigma_px"] == 0:
                assert t["deterministic"] and t["success_ci95"] is None, t
            else:
                lo, hi = t["success_ci95"]
                assert lo <= t["success_rate"] <= hi, t
        for v in card["verdicts"]:
            assert VERDICT_KEYS <= set(v), (law, VERDICT_KEYS - set(v))
            assert v["verdict"] in ("better", "worse", "no difference", "too few trials to tell"), v
            if v["test"].endswith("sigma_px=0"):
                assert v["p_value"] is None and v["p_adjusted"] is None, v
            elif v["p_value"] is not None:
                assert v["p_adjusted"] >= v["p_value"], v
        # Every law but itself, per test and metric.
        assert len(card["verdicts"]) == len(card["tests"]) * 2 * (len(cards) - 1), law
        page = open(os.path.join(folder, "cards", law, "card.html"), encoding="utf-8").read()
        assert "data:image/png;base64," in page and "<script>" in page, law
        assert "http://" not in page and "https://" not in page, law   # nothing fetched
        assert os.path.getsize(os.path.join(folder, "cards", law, "card.md")) > 1000
    board = open(os.path.join(folder, "leaderboard.md"), encoding="utf-8").read()
    for law in cards:
        assert f"| {law} |" in board, law
    assert os.path.isfile(os.path.join(folder, "leaderboard.html"))


def check_findings(cards):
    mine, kd, ibvs = cards["mine"], cards["kd"], cards["ibvs"]
    # Mean-interaction IBVS beats IBVS on task 1's large rotations, where IBVS retreats (4.1.4:
    # beyond about 165 deg): without noise by count, with noise by McNemar after Holm.
    v = verdict(mine, "ibvs", TASK1, "true_depth", 0)
    assert v["verdict"] == "better" and v["effect"] > 0, v
    for sigma in (0.4, 0.8):
        v = verdict(mine, "ibvs", TASK1, "true_depth", sigma)
        assert v["verdict"] == "better" and v["p_adjusted"] < 0.05, v
        lo, hi = v["effect_ci95"]
        assert 0 < lo <= v["effect"] <= hi, v
    t = test_of(ibvs, TASK1, "true_depth", 0)
    assert t["failures"].get("retreat", 0) >= 5, t
    # The verdicts are mirrored: IBVS is worse than mine there.
    assert verdict(ibvs, "mine", TASK1, "true_depth", 0.4)["verdict"] == "worse"
    # KD at 180 deg on task 1 stalls at about 158 px: steady, not zeroed (4.5.1's "KD fails
    # extremely close to 180 deg" holds by the paper's rule only as a success).
    t = test_of(kd, TASK1, "true_depth", 0)
    at = {s["magnitude"]: s for s in t["steady_at"]}
    assert 180 in at and 150 < at[180]["median_final_error_px"] < 165, t["steady_at"]
    assert t["steady"] >= 1 and t["zeroed"] + t["steady"] + t["failed"] == t["n"] == 37, t
    # HVS zeroes task 1 everywhere (4.5.1): better than IBVS on success with noise.
    assert verdict(cards["hvs"], "ibvs", TASK1, "true_depth", 0.4)["verdict"] == "better"
    hvs = test_of(cards["hvs"], TASK1, "true_depth", 0)
    assert hvs["zeroed"] == hvs["n"] == 37, hvs


def main(folder):
    cards = {law: load(folder, law) for law in LAWS}
    check_contract(folder, cards)
    check_findings(cards)
    print("check_cards: ok")


if __name__ == "__main__":
    main(sys.argv[1])
