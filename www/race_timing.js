// The race's clock as the page's panels share it.

/** Simulated time per race step, s (the planner's fixed step, `PLANNING_STEP_S`). */
export const STEP_S = 0.35;
/** A plot against time spans at least this much, s, so the first steps are not one wide block. */
export const MIN_PLOT_SPAN_S = 30;
