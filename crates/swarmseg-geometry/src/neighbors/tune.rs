//! How an `auto` search chooses its skin: by what each choice has cost per query, measured.
//!
//! Whether a Verlet list pays depends on the swarm in ways no cheap estimate predicted on the
//! workloads of docs/benchmarks.md: on a uniform cloud and a real run's start the list was 2×
//! faster than a fresh cell-list search, on a clumped cloud (40 neighbours a robot) and, on two
//! threads, a real run's middle the fresh search was 1.2–1.8× faster, and on a piled-up swarm
//! of 10⁴ robots (~190 neighbours a robot) a list with a smaller skin beat both.
//! So `auto` measures, as GROMACS tunes its list lifetime: it keeps three ways to answer a
//! query — the list with the whole skin, with half of it, and no list (a fresh search every
//! query) — times each over an *epoch* (a list: from its build to the query that needs the
//! next one, the build included; no list: [`FRESH_EPOCH`] queries), and uses the cheapest per
//! query. Now and then it measures a loser again, since a swarm changes as it runs: after
//! [`PROBE_EVERY`] queries, doubled each time the probed choice loses again (up to
//! [`PROBE_MAX`]), and again after [`PROBE_EVERY`] when the choice in use turns dearer by
//! half, so probing costs a few percent at most.
//!
//! A list can lose even before its build is counted: on a clumped cloud of 10⁶ robots its
//! ~40–100 candidates a robot, read from all over memory, cost 1.3–1.7× a fresh search per
//! query, and its epoch lasts ~20 queries of a second each. So the first query is followed by
//! one fresh search, timed ([`Tuner::wants_fresh_sample`]; the cell list's buffers are then
//! allocated and warm, as for every fresh search after it), and by the first list answering
//! the first query again as it is, timed too ([`Tuner::kept_sample`]). A list that costs more
//! than [`GIVE_UP`]× the fresh search on the queries it serves as it is is given up at once
//! ([`Tuner::gives_up`]), before the second query, rather than at the end of its epoch. (Not
//! judged on the query of its build: at 10⁶ robots its answer there also pays the build's
//! first touches of memory, and cost more than a fresh search where the list's later queries
//! cost less.) The smaller skins, not yet measured, are presumed to cost what it did until a
//! probe measures them.
//!
//! The choice changes only the time a query takes: every choice finds exactly the pairs of the
//! brute force, so results never depend on the clock.

/// The skins an `auto` search chooses from, as fractions of the configured skin (the last, 0:
/// no list).
pub const SKIN_FRACTIONS: [f64; 3] = [1.0, 0.5, 0.0];

/// The choice with no list.
pub const FRESH: usize = SKIN_FRACTIONS.len() - 1;

/// Queries timed per epoch of fresh searches.
pub const FRESH_EPOCH: u32 = 4;

/// A list is given up, before its epoch ends, when the queries it serves as it is cost more
/// than this many times the fresh search's. A list dearer than 1× cannot pay, since its builds
/// only add to that, but the first judgment is of one timing against one, and on a shared
/// 2-core VM single timings at 10⁶ robots moved by 20%: with no margin, a list 1.2–1.4× faster
/// on two threads was given up in one of two runs. A list within the margin is judged at the
/// end of its epoch, on all its queries.
pub const GIVE_UP: f64 = 1.2;

/// The most queries a choice's cost averages over. Its cost is the seconds of the queries it
/// answered over their count, so an epoch weighs by the queries it lasted: a list outrun after
/// one query (its build and one answer) moves the average of a list that served twenty a query
/// at a time by a twenty-first, where an equal-weight average of epochs moved it by half. Past
/// this many, the oldest queries weigh less, so the cost follows a swarm that changes.
pub const MEMORY: f64 = 64.0;

/// Queries between two measurements of a losing choice, at first.
pub const PROBE_EVERY: u64 = 256;

/// The most queries a list measured as a probe serves (its build is then spread over fewer
/// queries than it might have served, which only errs against the probe).
pub const PROBE_LIST: u32 = 32;

/// The longest wait between two measurements of a losing choice, in queries.
pub const PROBE_MAX: u64 = 2048;

/// The measured cost of each choice and the one in use.
#[derive(Clone, Debug)]
pub(crate) struct Tuner {
    /// The choice in use (an index into [`SKIN_FRACTIONS`]).
    arm: usize,
    /// Seconds per query of each choice, as last measured.
    cost: [Option<f64>; SKIN_FRACTIONS.len()],
    /// The queries each cost averages over (at most [`MEMORY`]).
    weight: [f64; SKIN_FRACTIONS.len()],
    /// When each choice was last measured (queries seen so far then).
    measured_at: [u64; SKIN_FRACTIONS.len()],
    /// Whether the epoch under way continues one of the same choice (its cost is then averaged
    /// with the last; after a switch it replaces it).
    continues: bool,
    /// Whether the epoch under way measures a choice that was losing.
    probing: bool,
    epoch_seconds: f64,
    /// The seconds of the epoch's queries that a list served as it was (not its build's query,
    /// whose answer also pays for the build's first touches of memory), and how many.
    epoch_kept_seconds: f64,
    epoch_kept: u32,
    epoch_queries: u32,
    queries: u64,
    since_probe: u64,
    probe_every: u64,
}

impl Default for Tuner {
    fn default() -> Self {
        Self {
            arm: 0,
            cost: [None; SKIN_FRACTIONS.len()],
            weight: [0.0; SKIN_FRACTIONS.len()],
            measured_at: [0; SKIN_FRACTIONS.len()],
            continues: false,
            probing: false,
            epoch_seconds: 0.0,
            epoch_kept_seconds: 0.0,
            epoch_kept: 0,
            epoch_queries: 0,
            queries: 0,
            since_probe: 0,
            probe_every: PROBE_EVERY,
        }
    }
}

impl Tuner {
    /// What each choice cost per query when last measured, seconds.
    pub(crate) fn costs(&self) -> [Option<f64>; SKIN_FRACTIONS.len()] {
        self.cost
    }

    /// Whether a list still in use should be given up to measure another choice: a list that
    /// never has to be rebuilt (a swarm at rest) would otherwise never let one be measured, so
    /// one that has served as many queries as the wait between probes is. (A list's epoch is
    /// otherwise left to end by itself: cut short, its build would weigh on fewer queries and
    /// the choice look dearer than it is.) A list measured as a probe is given up after
    /// [`PROBE_LIST`] queries.
    pub(crate) fn probe_due(&self) -> bool {
        let epoch = u64::from(self.epoch_queries);
        self.arm != FRESH
            && (epoch >= self.probe_every || (self.probing && epoch >= u64::from(PROBE_LIST)))
    }

    /// Whether a fresh search should be timed now, for [`Self::fresh_sample`]: once, right
    /// after the first query.
    pub(crate) fn wants_fresh_sample(&self) -> bool {
        self.queries == 1 && self.cost[FRESH].is_none()
    }

    /// A fresh search, timed after the first query, took `seconds`: the fresh search's cost
    /// until its own epoch measures it.
    pub(crate) fn fresh_sample(&mut self, seconds: f64) {
        self.cost[FRESH] = Some(seconds);
        self.weight[FRESH] = 1.0;
    }

    /// The list in use, built for the first query, answered it again in `seconds` (right
    /// after [`Self::fresh_sample`]): a query it served as it is, for [`Self::gives_up`], so
    /// that a list dearer than the fresh search is given up before the second query. (It is
    /// not a query of the epoch: its cost per query is what the real queries took.)
    pub(crate) fn kept_sample(&mut self, seconds: f64) {
        self.epoch_kept_seconds += seconds;
        self.epoch_kept += 1;
    }

    /// Whether the list in use costs more per query it serves as it is than [`GIVE_UP`]× the
    /// fresh search as last measured: then it is given up before its epoch ends.
    pub(crate) fn gives_up(&self) -> bool {
        self.arm != FRESH
            && self.epoch_kept > 0
            && self.cost[FRESH].is_some_and(|fresh| {
                self.epoch_kept_seconds > GIVE_UP * fresh * f64::from(self.epoch_kept)
            })
    }

    /// One query answered by the choice in use took `seconds`; `built`: a list was built for it.
    pub(crate) fn record(&mut self, seconds: f64, built: bool) {
        self.epoch_seconds += seconds;
        if !built {
            self.epoch_kept_seconds += seconds;
            self.epoch_kept += 1;
        }
        self.epoch_queries += 1;
        self.queries += 1;
        self.since_probe += 1;
    }

    /// A query needs a new list (or, with none in use, a new search): ends the epoch if it is
    /// complete and returns the choice for the next. `allowed(arm)` says which choices the
    /// swarm's motion leaves (a list it would outrun within a query or two is not one); the
    /// fresh search always is.
    pub(crate) fn decide(&mut self, allowed: impl Fn(usize) -> bool) -> usize {
        let allowed = |a: usize| a == FRESH || allowed(a);
        let epoch_done =
            self.epoch_queries > 0 && (self.arm != FRESH || self.epoch_queries >= FRESH_EPOCH);
        if !epoch_done {
            if !allowed(self.arm) {
                self.switch(FRESH);
            }
            return self.arm;
        }
        let gave_up = self.gives_up();
        let n = f64::from(self.epoch_queries);
        let x = self.epoch_seconds / n;
        let arm = self.arm;
        let (c, w) = match self.cost[arm] {
            Some(c) if self.continues => {
                if x > 1.5 * c {
                    // The swarm changed: what lost before may win now.
                    self.probe_every = PROBE_EVERY;
                }
                (c, self.weight[arm])
            }
            _ => (0.0, 0.0),
        };
        self.cost[arm] = Some((w * c + self.epoch_seconds) / (w + n));
        self.weight[arm] = (w + n).min(MEMORY);
        self.measured_at[arm] = self.queries;
        self.epoch_seconds = 0.0;
        self.epoch_kept_seconds = 0.0;
        self.epoch_kept = 0;
        self.epoch_queries = 0;
        if gave_up {
            // A list that lost without its build: the smaller skins are presumed to cost as
            // much (a probe measures them, the stalest first).
            for a in 0..FRESH {
                if self.cost[a].is_none() {
                    self.cost[a] = self.cost[arm];
                    self.measured_at[a] = 0;
                }
            }
        }
        let arms = (0..SKIN_FRACTIONS.len()).filter(|&a| allowed(a));
        if let Some(untried) = arms.clone().find(|&a| self.cost[a].is_none()) {
            self.switch(untried);
            return self.arm;
        }
        let cost = |a: usize| self.cost[a].unwrap_or(f64::INFINITY);
        let best = arms
            .clone()
            .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
            .unwrap_or(FRESH);
        if self.probing {
            self.probing = false;
            self.probe_every = if best == arm {
                PROBE_EVERY
            } else {
                (2 * self.probe_every).min(PROBE_MAX)
            };
        }
        if self.since_probe >= self.probe_every {
            self.since_probe = 0;
            let stalest = arms
                .filter(|&a| a != best)
                .min_by_key(|&a| self.measured_at[a]);
            if let Some(a) = stalest {
                self.probing = true;
                self.switch(a);
                return self.arm;
            }
        }
        self.switch(best);
        self.arm
    }

    /// Takes `arm` for the next epoch (every caller has just emptied the epoch's tally, or had
    /// none to empty).
    fn switch(&mut self, arm: usize) {
        self.continues = arm == self.arm;
        self.arm = arm;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `queries` queries whose cost per query is `cost(arm)` (a list's build counted in its
    /// first query: `build(arm)`), each list lasting `life` queries; returns the queries spent
    /// on each choice.
    fn drive(
        queries: u64,
        life: u32,
        cost: impl Fn(usize) -> f64,
        build: impl Fn(usize) -> f64,
    ) -> [u64; 3] {
        drive_lives(0..queries, |_| life, cost, build)
    }

    /// [`drive`] over the queries `queries` (the spent counts start at the range's start), a
    /// list built at query `q` lasting `life(q)` queries.
    fn drive_lives(
        queries: std::ops::Range<u64>,
        life: impl Fn(u64) -> u32,
        cost: impl Fn(usize) -> f64,
        build: impl Fn(usize) -> f64,
    ) -> [u64; 3] {
        let mut t = Tuner::default();
        let mut spent = [0; 3];
        let mut age = 0;
        let mut lasts = life(0);
        let mut arm = t.decide(|_| true);
        for q in 0..queries.end {
            if arm == FRESH || age == lasts || t.probe_due() || t.gives_up() {
                arm = t.decide(|_| true);
                age = 0;
                lasts = life(q);
            }
            let built = if age == 0 && arm != FRESH {
                build(arm)
            } else {
                0.0
            };
            age += 1;
            t.record(cost(arm) + built, built > 0.0);
            if queries.contains(&q) {
                spent[arm] += 1;
            }
            if t.wants_fresh_sample() {
                t.fresh_sample(cost(FRESH));
                if arm != FRESH {
                    t.kept_sample(cost(arm));
                }
            }
        }
        spent
    }

    #[test]
    fn a_list_dearer_than_the_fresh_search_without_its_build_is_given_up_at_once() {
        // The fresh search, timed after the first query, is cheaper than the list's queries
        // even without its build (the list timed then too, answering the first query again):
        // the list serves its build's query only, the smaller skin none.
        let spent = drive(20, 20, |a| [1.7, 1.6, 1.0][a], |_| 4.0);
        assert_eq!(spent, [1, 0, 19]);
        // Cheaper per query, the list keeps its epoch (and wins: no build after the first).
        let spent = drive(20, 20, |a| [0.95, 1.6, 1.0][a], |_| 4.0);
        assert_eq!(spent, [20, 0, 0]);
        // Dearer by more than the margin, it is given up too.
        let spent = drive(20, 20, |a| [1.3, 1.6, 1.0][a], |_| 4.0);
        assert_eq!(spent, [1, 0, 19]);
        // Dearer by less, it is judged at the end of its epoch, with its build: it loses then
        // (and the half skin, untried, is measured next and given up after one served query).
        let spent = drive(40, 20, |a| [1.1, 1.6, 1.0][a], |_| 4.0);
        assert_eq!(spent, [20, 2, 18]);
        // Without the fresh sample, nothing is given up before the epoch ends.
        let mut t = Tuner::default();
        assert_eq!(t.decide(|_| true), 0);
        t.record(5.0, true);
        t.record(1.7, false);
        assert!(!t.gives_up());
        // With it, only after a query the list served as it was (not the build's own).
        let mut t = Tuner::default();
        assert_eq!(t.decide(|_| true), 0);
        t.record(5.0, true);
        t.fresh_sample(1.0);
        assert!(!t.gives_up());
        t.record(1.7, false);
        assert!(t.gives_up());
        // Or after the list, timed answering its build's query again, was dearer.
        let mut t = Tuner::default();
        assert_eq!(t.decide(|_| true), 0);
        t.record(5.0, true);
        t.fresh_sample(1.0);
        t.kept_sample(1.7);
        assert!(t.gives_up());
        // Given up: the untried half skin is presumed as dear, so the fresh search is next.
        assert_eq!(t.decide(|_| true), FRESH);
        assert_eq!(t.costs()[1], t.costs()[0]);
    }

    #[test]
    fn settles_on_the_cheapest_choice_and_probes_a_little() {
        // The fresh search is cheapest.
        let spent = drive(20_000, 20, |a| [1.4, 1.2, 1.0][a], |_| 2.0);
        assert!(spent[FRESH] > 19_000, "{spent:?}");
        // The whole skin is cheapest (its list lasts longest).
        let spent = drive(20_000, 20, |a| [1.0, 1.0, 2.0][a], |a| [2.0, 8.0, 0.0][a]);
        assert!(spent[0] > 19_000, "{spent:?}");
        // Half the skin.
        let spent = drive(20_000, 20, |a| [1.5, 1.0, 1.6][a], |_| 2.0);
        assert!(spent[1] > 19_000, "{spent:?}");
        // A swarm at rest: no list ever has to be rebuilt, and the others are measured anyway.
        let spent = drive(20_000, u32::MAX, |a| [1.2, 1.0, 2.0][a], |_| 2.0);
        assert!(spent[1] > 19_000, "{spent:?}");
    }

    #[test]
    fn a_list_outrun_after_one_query_weighs_as_one_query() {
        // Half the skin is cheapest (1.1 a query with its build spread over 20), then, once,
        // the swarm outruns its list after one query (3.0: the build and the answer). Averaged
        // by epochs that list would cost 2.05 and lose to the fresh search's 1.3 until the next
        // probe; by queries it costs 1.19 and is kept.
        let cost = |a: usize| [1.8, 1.0, 1.3][a];
        let outrun = std::cell::Cell::new(false);
        let life = |q: u64| {
            if q >= 3000 && !outrun.replace(true) {
                1
            } else {
                20
            }
        };
        let before = drive_lives(2000..3000, life, cost, |_| 2.0);
        assert!(before[1] > 990, "{before:?}");
        let after = drive_lives(3000..3300, life, cost, |_| 2.0);
        assert!(after[1] > 290, "{after:?}");
    }

    #[test]
    fn follows_a_swarm_that_changes() {
        let mut t = Tuner::default();
        let mut spent = [0u64; 3];
        for phase in 0..2 {
            // First the list pays (for 10⁵ queries), then the fresh search does.
            let cost = |a: usize| {
                if phase == 0 {
                    [1.0, 1.1, 3.0][a]
                } else {
                    [3.0, 2.5, 1.0][a]
                }
            };
            let mut queries = 0;
            while queries < 100_000 {
                let a = t.decide(|_| true);
                for _ in 0..if a == FRESH { 1 } else { 10 } {
                    t.record(cost(a), false);
                    queries += 1;
                    if phase == 1 {
                        spent[a] += 1;
                    }
                }
            }
        }
        assert!(spent[FRESH] > 97_000, "{spent:?}");
    }

    #[test]
    fn a_choice_the_motion_rules_out_is_left_at_once() {
        let mut t = Tuner::default();
        assert_eq!(t.decide(|_| true), 0);
        t.record(1.0, false);
        assert_eq!(t.decide(|a| a == FRESH), FRESH);
        t.record(1.0, false);
        // Still ruled out: the fresh search, whatever the costs.
        for _ in 0..100 {
            assert_eq!(t.decide(|a| a == FRESH), FRESH);
            t.record(5.0, false);
        }
        assert!(t.costs()[FRESH].is_some());
    }
}
