// The viewer's timeline: one list of frames over the whole plan. Configuration k is a still
// frame; the trajectory from k to k + 1 contributes its (sub-sampled) waypoints, step after step,
// on one clock. Pure functions over the embedded plan data (no DOM, no three.js).

// Returns { frames, configurationFrame }: frames[i] = { time_s, configuration, trajectory, step,
// object, links, label }; configurationFrame[k] = index of configuration k's still frame.
export function buildTimeline(data) {
  const frames = [];
  const configurationFrame = [];
  const byFrom = new Map();
  data.trajectories.forEach((trajectory, index) => byFrom.set(trajectory.from, index));
  let time = 0.0;
  data.configurations.forEach((configuration, k) => {
    configurationFrame.push(frames.length);
    frames.push({
      time_s: time,
      configuration: k,
      trajectory: -1,
      step: -1,
      object: configuration.object_pose,
      links: configuration.links,
      label: `q${k} at rest`,
    });
    const index = byFrom.get(k);
    if (index === undefined || k + 1 >= data.configurations.length) return;
    const trajectory = data.trajectories[index];
    let stepStart = time;
    trajectory.steps.forEach((step, s) => {
      for (const frame of step.frames) {
        frames.push({
          time_s: stepStart + frame.t,
          configuration: k,
          trajectory: index,
          step: s,
          object: frame.object,
          links: frame.links,
          label: `q${k} \u2192 q${k + 1}: step ${s + 1}/${trajectory.steps.length} ${step.kind}` +
            ` (${step.arm} arm), t = ${(stepStart + frame.t - time).toFixed(2)} s`,
        });
      }
      stepStart += step.duration_s;
    });
    // the next still frame comes strictly later, so playback always ends on it
    time = Math.max(stepStart, time) + 1e-3;
  });
  return { frames, configurationFrame };
}

// Index of the last frame whose time is <= t (binary search; frames are in time order).
export function frameAtTime(timeline, t) {
  const frames = timeline.frames;
  let lo = 0;
  let hi = frames.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].time_s <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
