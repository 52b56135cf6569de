"""Single-file PPO for continuous actions, in CleanRL's style (ppo_continuous_action.py),
on any creep_env task through its id alone.

    python examples/cleanrl_ppo.py --env-id creep_env:creep_env/CreepingGaitContext-v0
    python examples/cleanrl_ppo.py --env-id creep_env:creep_env/CreepingGaitHexapod-v0 \
        --total-timesteps 100000 --seed 3

Gymnasium 1.x and torch only (plus creep_env, imported by the module-prefix id); every
hyperparameter is a field of ``Args`` (``--help`` lists them); all seeding happens in
``seed_everything``. The episodes of these tasks last one step, so the vector env is
built with ``autoreset_mode=SAME_STEP``: with Gymnasium's default NEXT_STEP every
other step would be a reset that PPO would learn from as a zero-reward transition.
Every finished episode's return (one reward, or the sum of the walking task's) is
scored with ``creep_env.score`` at the episode's beta (its first observation; used by
the contextual id only). The discount defaults to 0 (one-step episodes); pass
``--gamma 0.99 --gae-lambda 0.95`` for ``CreepingGaitWalk-v0``. At the end the
deterministic policy (the Gaussian's mean, clipped) is evaluated and one JSON line is
printed: ``{"env_id", "seed", "env_steps", "wall_time", "train_score", "eval_score",
"eval_return"}``.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import itertools
import json
import random
import time
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from torch import nn
from torch.distributions.normal import Normal


@dataclass
class Args:
    """Hyperparameters (CleanRL's names); each becomes a ``--kebab-case`` option."""

    env_id: str = "creep_env:creep_env/CreepingGait-v0"
    """the id, with the module prefix so that no import is needed"""
    seed: int = 1
    """seed of python, numpy, torch and the environments"""
    torch_deterministic: bool = True
    """torch.backends.cudnn.deterministic"""
    total_timesteps: int = 50_000
    """total environment steps (= episodes: one step each)"""
    learning_rate: float = 1e-3
    """Adam step size"""
    num_envs: int = 16
    """parallel environments (SyncVectorEnv, SAME_STEP autoreset)"""
    num_steps: int = 16
    """steps per environment per rollout"""
    anneal_lr: bool = True
    """linear learning-rate decay to 0"""
    gamma: float = 0.0
    """discount: one-step episodes, nothing to discount"""
    gae_lambda: float = 0.0
    """GAE lambda (irrelevant for one-step episodes)"""
    num_minibatches: int = 4
    """minibatches per epoch"""
    update_epochs: int = 10
    """epochs per rollout"""
    norm_adv: bool = True
    """normalise advantages per minibatch"""
    clip_coef: float = 0.2
    """PPO ratio clip"""
    clip_vloss: bool = True
    """clipped value loss"""
    ent_coef: float = 0.0
    """entropy bonus"""
    vf_coef: float = 0.5
    """value-loss coefficient"""
    max_grad_norm: float = 0.5
    """gradient-norm clip"""
    target_kl: float | None = None
    """stop an update past this approximate KL (None: never)"""
    hidden: int = 64
    """width of the two hidden layers"""
    eval_episodes: int = 256
    """episodes of the final deterministic evaluation"""


_TRUE, _FALSE = ("true", "yes", "1"), ("false", "no", "0")


def _boolean(text: str) -> bool:
    """``true/yes/1`` or ``false/no/0`` (any case); anything else is a usage error."""
    if text.lower() in _TRUE + _FALSE:
        return text.lower() in _TRUE
    raise argparse.ArgumentTypeError(f"{text!r} is not a boolean: use true or false")


def _or_none(kind: type) -> Any:
    """A parser of ``kind`` that also takes ``none`` (for ``X | None`` fields)."""

    def parse(text: str) -> Any:
        return None if text.lower() == "none" else kind(text)

    parse.__name__ = f"{kind.__name__} or none"  # argparse's "invalid ... value" names it
    return parse


def _field_docs() -> dict[str, str]:
    """The docstring under each field of ``Args`` (what tyro shows in ``--help``)."""
    (cls,) = ast.parse(inspect.getsource(Args)).body
    assert isinstance(cls, ast.ClassDef)
    docs = {}
    for stmt, nxt in itertools.pairwise(cls.body):
        if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
            continue
        if isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant):
            docs[stmt.target.id] = str(nxt.value.value)
    return docs


def parse_args(argv: Sequence[str] | None = None) -> Args:
    """``Args`` from the command line: one ``--kebab-case`` option per field, typed by its
    annotation (``X | None`` fields take ``none``, booleans ``true`` / ``false``).

    Our own argparse rather than tyro (CleanRL's parser): tyro would be a dependency of
    one example for these ~40 lines."""
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    hints, docs = typing.get_type_hints(Args), _field_docs()
    for f in dataclasses.fields(Args):
        kind, parse, metavar = hints[f.name], hints[f.name], None
        options = [a for a in typing.get_args(kind) if a is not type(None)]
        if len(options) == 1 and type(None) in typing.get_args(kind):
            parse, metavar = _or_none(options[0]), f"{options[0].__name__.upper()}|none"
        elif kind is bool:
            parse, metavar = _boolean, "true|false"
        p.add_argument(
            "--" + f.name.replace("_", "-"),
            type=parse,
            default=f.default,
            metavar=metavar,
            help=f"{docs.get(f.name, '')} (default: {f.default})",
        )
    return Args(**vars(p.parse_args(argv)))


def seed_everything(seed: int, torch_deterministic: bool) -> np.random.Generator:
    """All seeding in one place; returns the generator for anything else random."""
    random.seed(seed)
    np.random.seed(seed)  # noqa: NPY002  (legacy global state, for libraries that use it)
    torch.manual_seed(seed)
    torch.backends.cudnn.deterministic = torch_deterministic
    return np.random.default_rng(seed)


def make_env(env_id: str) -> Any:
    """A thunk for the vector env: the id alone, with CleanRL's wrappers."""

    def thunk() -> gym.Env[Any, Any]:
        env = gym.make(env_id)
        env = gym.wrappers.ClipAction(env)
        return gym.wrappers.RecordEpisodeStatistics(env)

    return thunk


def layer_init(layer: nn.Linear, std: float = float(np.sqrt(2)), bias: float = 0.0) -> nn.Linear:
    torch.nn.init.orthogonal_(layer.weight, std)
    torch.nn.init.constant_(layer.bias, bias)
    return layer


class Agent(nn.Module):
    """CleanRL's continuous-action agent: separate critic and actor MLPs (tanh), a
    state-independent log standard deviation."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: int) -> None:
        super().__init__()
        self.critic = nn.Sequential(
            layer_init(nn.Linear(obs_dim, hidden)),
            nn.Tanh(),
            layer_init(nn.Linear(hidden, hidden)),
            nn.Tanh(),
            layer_init(nn.Linear(hidden, 1), std=1.0),
        )
        self.actor_mean = nn.Sequential(
            layer_init(nn.Linear(obs_dim, hidden)),
            nn.Tanh(),
            layer_init(nn.Linear(hidden, hidden)),
            nn.Tanh(),
            layer_init(nn.Linear(hidden, act_dim), std=0.01),
        )
        self.actor_logstd = nn.Parameter(torch.zeros(1, act_dim))

    def get_value(self, x: torch.Tensor) -> torch.Tensor:
        out: torch.Tensor = self.critic(x)
        return out

    def get_action_and_value(
        self, x: torch.Tensor, action: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        mean = self.actor_mean(x)
        std = torch.exp(self.actor_logstd.expand_as(mean))
        probs = Normal(mean, std)
        if action is None:
            action = probs.sample()  # type: ignore[no-untyped-call]
        logp = probs.log_prob(action).sum(1)  # type: ignore[no-untyped-call]
        entropy = probs.entropy().sum(1)  # type: ignore[no-untyped-call]
        return action, logp, entropy, self.critic(x)


def episode_scores(env_id: str, returns: Sequence[float], betas: Sequence[float]) -> list[float]:
    """Normalised scores (``creep_env.score``) of finished episodes, each at the beta its
    episode started with (used only by the contextual id); [] for ids without scores."""
    import creep_env
    from creep_env.scores import score_refs

    ref = score_refs().get(env_id.split(":", 1)[-1])
    if ref is None:
        return []
    return [
        creep_env.score(env_id, r, beta=b if ref.contextual else None)
        for r, b in zip(returns, betas, strict=True)
    ]


def evaluate(agent: Agent, args: Args) -> tuple[float, float]:
    """Mean return and mean score of the deterministic policy (mean action, clipped)
    over ``eval_episodes`` whole episodes."""
    env = gym.make(args.env_id)
    low, high = env.action_space.low, env.action_space.high  # type: ignore[attr-defined]
    obs, _ = env.reset(seed=args.seed + 10_000)
    returns, betas = [], []
    for _ in range(args.eval_episodes):
        betas.append(float(obs[0]))
        total, done = 0.0, False
        while not done:
            with torch.no_grad():
                mean = agent.actor_mean(torch.as_tensor(obs[None], dtype=torch.float32))
            obs, reward, terminated, truncated, _ = env.step(np.clip(mean.numpy()[0], low, high))
            total += float(reward)
            done = bool(terminated or truncated)
        returns.append(total)
        obs, _ = env.reset()
    env.close()
    scores = episode_scores(args.env_id, returns, betas)
    return float(np.mean(returns)), float(np.mean(scores)) if scores else float("nan")


def train(args: Args) -> dict[str, Any]:
    """Run PPO; returns the summary printed by ``main``."""
    batch_size = args.num_envs * args.num_steps
    minibatch_size = max(batch_size // args.num_minibatches, 1)
    num_iterations = max(args.total_timesteps // batch_size, 1)
    rng = seed_everything(args.seed, args.torch_deterministic)
    torch.set_num_threads(1)
    device = torch.device("cpu")

    envs = gym.vector.SyncVectorEnv(
        [make_env(args.env_id) for _ in range(args.num_envs)],
        autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
    )
    obs_space, act_space = envs.single_observation_space, envs.single_action_space
    assert isinstance(act_space, gym.spaces.Box), "only continuous action spaces are supported"
    assert obs_space.shape is not None and act_space.shape is not None
    agent = Agent(int(np.prod(obs_space.shape)), int(np.prod(act_space.shape)), args.hidden)
    agent.to(device)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-5)

    obs = torch.zeros((args.num_steps, args.num_envs, *obs_space.shape), device=device)
    actions = torch.zeros((args.num_steps, args.num_envs, *act_space.shape), device=device)
    logprobs = torch.zeros((args.num_steps, args.num_envs), device=device)
    rewards = torch.zeros((args.num_steps, args.num_envs), device=device)
    dones = torch.zeros((args.num_steps, args.num_envs), device=device)
    values = torch.zeros((args.num_steps, args.num_envs), device=device)

    global_step = 0
    start = time.perf_counter()
    next_obs_np, _ = envs.reset(seed=int(rng.integers(2**31)))
    envs.action_space.seed(int(rng.integers(2**31)))
    next_obs = torch.as_tensor(next_obs_np, dtype=torch.float32, device=device)
    next_done = torch.zeros(args.num_envs, device=device)
    recent_scores: list[float] = []
    ep_return = np.zeros(args.num_envs)
    ep_beta = next_obs_np[:, 0].astype(np.float64)  # the context an episode started with

    for iteration in range(1, num_iterations + 1):
        if args.anneal_lr:
            frac = 1.0 - (iteration - 1.0) / num_iterations
            optimizer.param_groups[0]["lr"] = frac * args.learning_rate
        for step in range(args.num_steps):
            global_step += args.num_envs
            obs[step] = next_obs
            dones[step] = next_done
            with torch.no_grad():
                action, logprob, _, value = agent.get_action_and_value(next_obs)
                values[step] = value.flatten()
            actions[step] = action
            logprobs[step] = logprob
            next_obs_np, reward, terminations, truncations, _ = envs.step(action.cpu().numpy())
            next_done_np = np.logical_or(terminations, truncations)
            rewards[step] = torch.as_tensor(reward, dtype=torch.float32, device=device)
            next_obs = torch.as_tensor(next_obs_np, dtype=torch.float32, device=device)
            next_done = torch.as_tensor(next_done_np, dtype=torch.float32, device=device)
            ep_return += reward
            done_idx = np.flatnonzero(next_done_np)  # SAME_STEP: next_obs starts a new one
            recent_scores = (
                recent_scores
                + episode_scores(
                    args.env_id, ep_return[done_idx].tolist(), ep_beta[done_idx].tolist()
                )
            )[-4 * args.num_envs * args.num_steps :]
            ep_return[done_idx] = 0.0
            ep_beta[done_idx] = next_obs_np[done_idx, 0]

        with torch.no_grad():  # GAE (CleanRL's loop; with done every step it is r - V)
            next_value = agent.get_value(next_obs).reshape(1, -1)
            advantages = torch.zeros_like(rewards, device=device)
            lastgaelam = torch.zeros(args.num_envs, device=device)
            for t in reversed(range(args.num_steps)):
                if t == args.num_steps - 1:
                    nextnonterminal, nextvalues = 1.0 - next_done, next_value
                else:
                    nextnonterminal, nextvalues = 1.0 - dones[t + 1], values[t + 1]
                delta = rewards[t] + args.gamma * nextvalues * nextnonterminal - values[t]
                lastgaelam = (
                    delta + args.gamma * args.gae_lambda * nextnonterminal * lastgaelam
                ).flatten()
                advantages[t] = lastgaelam
            returns = advantages + values

        b_obs = obs.reshape((-1, *obs_space.shape))
        b_logprobs = logprobs.reshape(-1)
        b_actions = actions.reshape((-1, *act_space.shape))
        b_advantages = advantages.reshape(-1)
        b_returns = returns.reshape(-1)
        b_values = values.reshape(-1)
        b_inds = np.arange(batch_size)
        for _epoch in range(args.update_epochs):
            rng.shuffle(b_inds)
            approx_kl = torch.zeros(())
            for start_i in range(0, batch_size, minibatch_size):
                mb = b_inds[start_i : start_i + minibatch_size]
                _, newlogprob, entropy, newvalue = agent.get_action_and_value(
                    b_obs[mb], b_actions[mb]
                )
                logratio = newlogprob - b_logprobs[mb]
                ratio = logratio.exp()
                with torch.no_grad():
                    approx_kl = ((ratio - 1) - logratio).mean()
                mb_adv = b_advantages[mb]
                if args.norm_adv and len(mb) > 1:
                    mb_adv = (mb_adv - mb_adv.mean()) / (mb_adv.std() + 1e-8)
                pg_loss = torch.max(
                    -mb_adv * ratio,
                    -mb_adv * torch.clamp(ratio, 1 - args.clip_coef, 1 + args.clip_coef),
                ).mean()
                newvalue = newvalue.view(-1)
                if args.clip_vloss:
                    v_unclipped = (newvalue - b_returns[mb]) ** 2
                    v_clipped = b_values[mb] + torch.clamp(
                        newvalue - b_values[mb], -args.clip_coef, args.clip_coef
                    )
                    v_loss = 0.5 * torch.max(v_unclipped, (v_clipped - b_returns[mb]) ** 2).mean()
                else:
                    v_loss = 0.5 * ((newvalue - b_returns[mb]) ** 2).mean()
                loss = pg_loss - args.ent_coef * entropy.mean() + v_loss * args.vf_coef
                optimizer.zero_grad()
                loss.backward()  # type: ignore[no-untyped-call]
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()
            if args.target_kl is not None and approx_kl > args.target_kl:
                break
    envs.close()
    wall = time.perf_counter() - start
    eval_return, eval_score = evaluate(agent, args)
    return {
        "env_id": args.env_id,
        "seed": args.seed,
        "env_steps": global_step,
        "wall_time": round(wall, 3),
        "train_score": float(np.mean(recent_scores)) if recent_scores else None,
        "eval_score": eval_score,
        "eval_return": eval_return,
    }


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    summary = train(parse_args(argv))
    print(json.dumps(summary))
    return summary


if __name__ == "__main__":
    main()
