"""Calibration of the CNN's scores (issue 24): temperature scaling fitted by likelihood, and the
expected calibration error (ECE) with its reliability diagram.

A reading's score p enters the belief update as the probability that the top digit is right
(conflation, paper eq. 2), so a score must mean what it says: of the readings that score 0.9,
nine in ten should be right. Temperature scaling (Guo et al., ICML 2017) divides the logits by
one number T > 0 fitted by maximum likelihood on a validation split (crops of digit images that
neither trained the CNN nor are carried by a target); it changes no argmax, only confidences.
Plain NumPy: this runs once, offline (`scripts/calibrate_digit_cnn.py`).
"""

from __future__ import annotations

import numpy as np


def log_softmax(logits: np.ndarray) -> np.ndarray:
    z = logits - logits.max(axis=-1, keepdims=True)
    return z - np.log(np.exp(z).sum(axis=-1, keepdims=True))


def nll(logits: np.ndarray, labels: np.ndarray, temperature: float) -> float:
    """Mean negative log-likelihood (nats) of `labels` (N,) under softmax(logits (N, K) / T)."""
    logp = log_softmax(np.asarray(logits, np.float64) / temperature)
    return float(-np.mean(logp[np.arange(len(labels)), labels]))


def fit_temperature(logits: np.ndarray, labels: np.ndarray, lo: float = 0.05, hi: float = 20.0) -> float:
    """The T in [lo, hi] of least NLL: a log-spaced grid, then golden-section search around its
    best point (the NLL is convex in 1/T, so unimodal in T)."""
    if len(labels) == 0:
        raise ValueError("fit_temperature: no samples")
    grid = np.geomspace(lo, hi, 81)
    i = int(np.argmin([nll(logits, labels, t) for t in grid]))
    a, b = np.log(grid[max(i - 1, 0)]), np.log(grid[min(i + 1, len(grid) - 1)])
    g = (np.sqrt(5.0) - 1.0) / 2.0
    f = lambda u: nll(logits, labels, float(np.exp(u)))
    c, d = b - g * (b - a), a + g * (b - a)
    for _ in range(40):
        if f(c) < f(d):
            b = d
        else:
            a = c
        c, d = b - g * (b - a), a + g * (b - a)
    return float(np.exp(0.5 * (a + b)))


def reliability(confidence: np.ndarray, correct: np.ndarray, bins: int = 10) -> dict:
    """Per equal-width confidence bin on [0, 1]: count, mean confidence and accuracy (NaN where
    empty), and the bin edges."""
    confidence, correct = np.asarray(confidence, np.float64), np.asarray(correct, np.float64)
    edges = np.linspace(0.0, 1.0, bins + 1)
    which = np.clip(np.searchsorted(edges, confidence, side="right") - 1, 0, bins - 1)  # [e_i, e_i+1), 1.0 in the last
    count = np.bincount(which, minlength=bins)
    with np.errstate(invalid="ignore"):
        conf = np.bincount(which, confidence, bins) / count
        acc = np.bincount(which, correct, bins) / count
    return {"edges": edges, "count": count, "confidence": conf, "accuracy": acc}


def expected_calibration_error(confidence: np.ndarray, correct: np.ndarray, bins: int = 10) -> float:
    """ECE = sum over bins of (n_b / N) |accuracy_b - mean confidence_b| (equal-width bins)."""
    r = reliability(confidence, correct, bins)
    n = r["count"].sum()
    if n == 0:
        raise ValueError("expected_calibration_error: no samples")
    full = r["count"] > 0
    return float(np.sum(r["count"][full] / n * np.abs(r["accuracy"][full] - r["confidence"][full])))
