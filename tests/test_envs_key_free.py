"""The ordered encoding's ``key_actions="free"``: sort keys read without saturation."""

from __future__ import annotations

import numpy as np
import pytest
from action_samples import single_and_vector_rewards

from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.encodings import KEY_FREE_BOUND, make_encoding


@pytest.mark.parametrize("n", [4, 6, 8])
def test_free_keys_decode_like_the_clipped_keys_divided_by_the_bound(n: int) -> None:
    clip = make_encoding("ordered", n)
    free = make_encoding("ordered", n, key_actions="free")
    k = n - 1
    assert free.action_space.low[:k].tolist() == [-KEY_FREE_BOUND] * k
    assert free.action_space.high[k:].tolist() == [1.0] * (2 * n)
    rng = np.random.default_rng(n)
    acts = rng.normal(0.0, 3.0, (400, 3 * n - 1))
    scaled = acts.copy()
    scaled[:, :k] /= KEY_FREE_BOUND
    for a, s in zip(acts, scaled, strict=True):
        g0, g1 = clip.decode(s, 0.9), free.decode(a, 0.9)
        assert g1.phi == g0.phi and g1.gamma == g0.gamma
        # the order is the keys' own order: no ties where the clipped keys sit on a face
        assert g1.sequence_legs[1:] == tuple(int(i) + 2 for i in np.argsort(a[:k]))
    for b0, b1 in zip(clip.decode_batch(scaled, 0.9), free.decode_batch(acts, 0.9), strict=True):
        np.testing.assert_array_equal(b1, b0)


def test_keys_past_one_face_tie_when_clipped_and_not_when_free() -> None:
    clip = make_encoding("ordered", 6)
    free = make_encoding("ordered", 6, key_actions="free")
    a = np.zeros(17)
    a[:5] = [3.0, 2.0, -1.5, 1.5, -4.0]  # legs 2..6
    assert clip.decode(a, 0.9).sequence == "146235"  # ties at -1 (4, 6), +1 (2, 3, 5)
    assert free.decode(a, 0.9).sequence == "164532"
    assert np.array_equal(free.encode(free.decode(a, 0.9))[:5].argsort(), a[:5].argsort())


@pytest.mark.parametrize("n", [4, 6])
def test_env_single_and_vector_agree_with_free_keys(n: int) -> None:
    rng = np.random.default_rng(1)
    acts = rng.normal(0, 5, (64, 3 * n - 1)).astype(np.float32)
    vr, rs = single_and_vector_rewards(
        acts, beta=0.9, n_legs=n, key_actions="free", full_info=False
    )
    np.testing.assert_array_equal(vr, rs)


def test_bad_key_actions() -> None:
    with pytest.raises(ValueError, match="key_actions"):
        CreepingGaitEnv(key_actions="wrap")
    with pytest.raises(ValueError, match="ordered encoding"):
        CreepingGaitEnv(encoding="raw", key_actions="free")
    with pytest.raises(ValueError, match="ordered encoding"):
        make_encoding("raw", 4, key_actions="free")
    env = CreepingGaitEnv(key_actions="free")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([np.nan] * 11, dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(10, dtype=np.float32))
