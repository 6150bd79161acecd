#!/usr/bin/env python3
"""The same TD3 gradient step as pomdp_rl's, written the way CleanRL writes it, in plain PyTorch.

Hopper shapes (obs 11, act 3), 2 x 256 ReLU networks, batch 64, policy delay 2, target
smoothing noise 0.2 clipped at 0.5, polyak 0.995, Adam 1e-3; one thread. Transitions are sampled
from numpy arrays, as a replay buffer does. Prints "steps_per_second <value>".
"""
import argparse
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


class QNetwork(nn.Module):
    def __init__(self, obs_dim, act_dim):
        super().__init__()
        self.fc1 = nn.Linear(obs_dim + act_dim, 256)
        self.fc2 = nn.Linear(256, 256)
        self.fc3 = nn.Linear(256, 1)

    def forward(self, x, a):
        x = torch.cat([x, a], 1)
        return self.fc3(F.relu(self.fc2(F.relu(self.fc1(x)))))


class Actor(nn.Module):
    def __init__(self, obs_dim, act_dim):
        super().__init__()
        self.fc1 = nn.Linear(obs_dim, 256)
        self.fc2 = nn.Linear(256, 256)
        self.fc_mu = nn.Linear(256, act_dim)

    def forward(self, x):
        return torch.tanh(self.fc_mu(F.relu(self.fc2(F.relu(self.fc1(x))))))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=1000, help="gradient steps to time")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    obs_dim, act_dim, batch, size = 11, 3, 64, 20000
    rng = np.random.default_rng(0)
    observations = rng.standard_normal((size, obs_dim)).astype(np.float32)
    next_observations = rng.standard_normal((size, obs_dim)).astype(np.float32)
    actions = rng.uniform(-1, 1, (size, act_dim)).astype(np.float32)
    rewards = rng.standard_normal(size).astype(np.float32)
    dones = (rng.uniform(size=size) < 0.005).astype(np.float32)

    actor, target_actor = Actor(obs_dim, act_dim), Actor(obs_dim, act_dim)
    qf1, qf2 = QNetwork(obs_dim, act_dim), QNetwork(obs_dim, act_dim)
    qf1_target, qf2_target = QNetwork(obs_dim, act_dim), QNetwork(obs_dim, act_dim)
    target_actor.load_state_dict(actor.state_dict())
    qf1_target.load_state_dict(qf1.state_dict())
    qf2_target.load_state_dict(qf2.state_dict())
    q_optimizer = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=1e-3)
    actor_optimizer = torch.optim.Adam(list(actor.parameters()), lr=1e-3)
    gamma, tau, policy_noise, noise_clip, policy_frequency = 0.99, 0.005, 0.2, 0.5, 2

    def gradient_step(global_step):
        idx = rng.integers(0, size, batch)
        obs = torch.as_tensor(observations[idx])
        next_obs = torch.as_tensor(next_observations[idx])
        act = torch.as_tensor(actions[idx])
        rew = torch.as_tensor(rewards[idx])
        done = torch.as_tensor(dones[idx])
        with torch.no_grad():
            clipped_noise = (torch.randn_like(act) * policy_noise).clamp(-noise_clip, noise_clip)
            next_actions = (target_actor(next_obs) + clipped_noise).clamp(-1.0, 1.0)
            qf1_next = qf1_target(next_obs, next_actions)
            qf2_next = qf2_target(next_obs, next_actions)
            next_q = rew + (1 - done) * gamma * torch.min(qf1_next, qf2_next).view(-1)
        qf1_loss = F.mse_loss(qf1(obs, act).view(-1), next_q)
        qf2_loss = F.mse_loss(qf2(obs, act).view(-1), next_q)
        q_optimizer.zero_grad()
        (qf1_loss + qf2_loss).backward()
        q_optimizer.step()
        if global_step % policy_frequency == 0:
            actor_loss = -qf1(obs, actor(obs)).mean()
            actor_optimizer.zero_grad()
            actor_loss.backward()
            actor_optimizer.step()
            with torch.no_grad():
                for net, target in ((actor, target_actor), (qf1, qf1_target), (qf2, qf2_target)):
                    for p, tp in zip(net.parameters(), target.parameters()):
                        tp.data.copy_(tau * p.data + (1 - tau) * tp.data)

    for step in range(100):  # warm-up
        gradient_step(step)
    start = time.perf_counter()
    for step in range(args.steps):
        gradient_step(step)
    print(f"steps_per_second {args.steps / (time.perf_counter() - start):.1f}")


if __name__ == "__main__":
    main()
