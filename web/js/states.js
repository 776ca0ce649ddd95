// The run and study states as the daemon names them (common/include/wetgran/run/run_state.h and study_state.h),
// in one place for the page.
export const RUN = Object.freeze({ queued: 'queued', running: 'running', done: 'done', failed: 'failed', cancelled: 'cancelled' });
export const STUDY = Object.freeze({ running: 'running' });

// Queued or running: the run is still to be computed (and can be cancelled).
export const runIsOpen = (state) => state === RUN.queued || state === RUN.running;
// Failed or cancelled: the run ended without a result (and can be retried).
export const runIsRetryable = (state) => state === RUN.failed || state === RUN.cancelled;
