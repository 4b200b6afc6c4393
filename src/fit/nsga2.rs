//! A small binary NSGA-II (Deb et al. 2002) for two objectives to minimise:
//! fast non-dominated sorting, crowding distance, binary tournament,
//! uniform crossover and bit-flip mutation, all from one seeded PCG stream
//! (so a fixed seed reproduces the run bit for bit on one platform).
//!
//! Used by the paper's method (Sect. 2.3.4 b) with the genome = the binary
//! weight of each frequency line.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::HashMap;

/// Objective value given to genomes whose evaluation fails (too few lines
/// selected, singular fit): dominated by every feasible genome, finite so
/// crowding distances stay well defined.
pub(crate) const INFEASIBLE: f64 = 1e300;

/// GA settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GaConfig {
    pub population: usize,
    pub generations: usize,
    pub crossover_probability: f64,
    /// Expected number of flipped bits per child.
    pub mutation_bits: f64,
    pub seed: u64,
}

/// One member of the final non-dominated front.
#[derive(Debug, Clone)]
pub(crate) struct Member {
    pub genome: Vec<bool>,
    pub objectives: [f64; 2],
}

#[inline]
fn dominates(a: &[f64; 2], b: &[f64; 2]) -> bool {
    a[0] <= b[0] && a[1] <= b[1] && (a[0] < b[0] || a[1] < b[1])
}

/// Fronts (lists of indices) of the fast non-dominated sort.
fn non_dominated_sort(obj: &[[f64; 2]]) -> Vec<Vec<usize>> {
    let n = obj.len();
    let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    let mut fronts = vec![Vec::new()];
    for p in 0..n {
        for q in 0..n {
            if p == q {
                continue;
            }
            if dominates(&obj[p], &obj[q]) {
                dominated_by[p].push(q);
            } else if dominates(&obj[q], &obj[p]) {
                count[p] += 1;
            }
        }
        if count[p] == 0 {
            fronts[0].push(p);
        }
    }
    let mut i = 0;
    while i < fronts.len() && !fronts[i].is_empty() {
        let mut next = Vec::new();
        for &p in &fronts[i] {
            for &q in &dominated_by[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        i += 1;
        if !next.is_empty() {
            fronts.push(next);
        }
    }
    fronts
}

/// Crowding distance of the members of one front.
fn crowding(obj: &[[f64; 2]], front: &[usize]) -> Vec<f64> {
    let l = front.len();
    let mut d = vec![0.0; l];
    if l <= 2 {
        return vec![f64::INFINITY; l];
    }
    for m in [0, 1] {
        let mut idx: Vec<usize> = (0..l).collect();
        idx.sort_by(|&x, &y| obj[front[x]][m].total_cmp(&obj[front[y]][m]));
        let lo = obj[front[idx[0]]][m];
        let hi = obj[front[idx[l - 1]]][m];
        d[idx[0]] = f64::INFINITY;
        d[idx[l - 1]] = f64::INFINITY;
        let span = hi - lo;
        if span > 0.0 && span.is_finite() {
            for t in 1..l - 1 {
                let v = (obj[front[idx[t + 1]]][m] - obj[front[idx[t - 1]]][m]) / span;
                d[idx[t]] += v;
            }
        }
    }
    d
}

/// Rank (front index) and crowding distance of every member.
fn rank_and_crowd(obj: &[[f64; 2]]) -> (Vec<usize>, Vec<f64>, Vec<Vec<usize>>) {
    let fronts = non_dominated_sort(obj);
    let mut rank = vec![0; obj.len()];
    let mut crowd = vec![0.0; obj.len()];
    for (r, f) in fronts.iter().enumerate() {
        let c = crowding(obj, f);
        for (&i, &ci) in f.iter().zip(&c) {
            rank[i] = r;
            crowd[i] = ci;
        }
    }
    (rank, crowd, fronts)
}

/// Runs NSGA-II over genomes of `len` bits. `seeds` are put into the first
/// population as they are; the rest are random with a density of ones drawn
/// uniformly in [0.5, 1] per genome. Returns the first front of the final
/// population (duplicates removed) and the number of distinct evaluations.
pub(crate) fn run<F>(
    len: usize,
    cfg: &GaConfig,
    seeds: &[Vec<bool>],
    mut eval: F,
) -> (Vec<Member>, usize)
where
    F: FnMut(&[bool]) -> [f64; 2],
{
    let mut rng = Pcg64::seed_from_u64(cfg.seed);
    let pop_n = cfg.population.max(2);
    let mut cache: HashMap<Vec<bool>, [f64; 2]> = HashMap::new();
    let mut evaluate = |g: &Vec<bool>, cache: &mut HashMap<Vec<bool>, [f64; 2]>| -> [f64; 2] {
        if let Some(o) = cache.get(g) {
            return *o;
        }
        let mut o = eval(g);
        for v in &mut o {
            if !v.is_finite() {
                *v = INFEASIBLE;
            }
        }
        cache.insert(g.clone(), o);
        o
    };
    let mut pop: Vec<Vec<bool>> = seeds
        .iter()
        .filter(|g| g.len() == len)
        .take(pop_n)
        .cloned()
        .collect();
    while pop.len() < pop_n {
        let density = rng.random_range(0.5..=1.0);
        pop.push((0..len).map(|_| rng.random_bool(density)).collect());
    }
    let mut obj: Vec<[f64; 2]> = pop.iter().map(|g| evaluate(g, &mut cache)).collect();
    let pm = if len > 0 {
        (cfg.mutation_bits / len as f64).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let pc = cfg.crossover_probability.clamp(0.0, 1.0);
    for _gen in 0..cfg.generations {
        let (rank, crowd, _) = rank_and_crowd(&obj);
        let tournament = |rng: &mut Pcg64| -> usize {
            let a = rng.random_range(0..pop.len());
            let b = rng.random_range(0..pop.len());
            if rank[a] < rank[b] || (rank[a] == rank[b] && crowd[a] > crowd[b]) {
                a
            } else {
                b
            }
        };
        let mut children: Vec<Vec<bool>> = Vec::with_capacity(pop_n);
        while children.len() < pop_n {
            let pa = tournament(&mut rng);
            let pb = tournament(&mut rng);
            let (mut c1, mut c2) = (pop[pa].clone(), pop[pb].clone());
            if rng.random_bool(pc) {
                for i in 0..len {
                    if rng.random_bool(0.5) {
                        std::mem::swap(&mut c1[i], &mut c2[i]);
                    }
                }
            }
            for c in [&mut c1, &mut c2] {
                for bit in c.iter_mut() {
                    if rng.random_bool(pm) {
                        *bit = !*bit;
                    }
                }
            }
            children.push(c1);
            if children.len() < pop_n {
                children.push(c2);
            }
        }
        let child_obj: Vec<[f64; 2]> = children.iter().map(|g| evaluate(g, &mut cache)).collect();
        // Elitist replacement from parents ∪ children.
        let mut all = pop;
        all.extend(children);
        let mut all_obj = obj;
        all_obj.extend(child_obj);
        let (_, crowd_all, fronts) = rank_and_crowd(&all_obj);
        let mut next: Vec<usize> = Vec::with_capacity(pop_n);
        for f in &fronts {
            if next.len() + f.len() <= pop_n {
                next.extend(f);
            } else {
                let mut rest = f.clone();
                rest.sort_by(|&x, &y| crowd_all[y].total_cmp(&crowd_all[x]).then(x.cmp(&y)));
                next.extend(rest.into_iter().take(pop_n - next.len()));
                break;
            }
        }
        pop = next.iter().map(|&i| all[i].clone()).collect();
        obj = next.iter().map(|&i| all_obj[i]).collect();
    }
    let fronts = non_dominated_sort(&obj);
    let mut out: Vec<Member> = Vec::new();
    if let Some(f0) = fronts.first() {
        for &i in f0 {
            if obj[i][0] >= INFEASIBLE {
                continue;
            }
            if !out.iter().any(|m| m.genome == pop[i]) {
                out.push(Member {
                    genome: pop[i].clone(),
                    objectives: obj[i],
                });
            }
        }
    }
    out.sort_by(|x, y| x.objectives[0].total_cmp(&y.objectives[0]));
    let evals = cache.len();
    (out, evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort_and_crowding_on_a_known_set() {
        // Points on a line x + y = 1 are mutually non-dominated; (1,1) is
        // dominated by all of them.
        let obj = [[0.0, 1.0], [0.5, 0.5], [1.0, 0.0], [1.0, 1.0]];
        let f = non_dominated_sort(&obj);
        assert_eq!(f[0], vec![0, 1, 2]);
        assert_eq!(f[1], vec![3]);
        let c = crowding(&obj, &f[0]);
        assert!(c[0].is_infinite() && c[2].is_infinite());
        // Interior point: (1 − 0)/1 per objective, two objectives.
        assert_eq!(c[1], 2.0);
    }

    #[test]
    fn finds_the_tradeoff_of_a_toy_problem() {
        // f1 = number of zeros, f2 = number of ones: every genome is Pareto
        // optimal; the run must be reproducible for a seed.
        let cfg = GaConfig {
            population: 12,
            generations: 10,
            crossover_probability: 0.9,
            mutation_bits: 1.0,
            seed: 7,
        };
        let f = |g: &[bool]| {
            let ones = g.iter().filter(|&&b| b).count() as f64;
            [g.len() as f64 - ones, ones]
        };
        let (a, na) = run(16, &cfg, &[], f);
        let (b, nb) = run(16, &cfg, &[], f);
        assert_eq!(na, nb);
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.genome, y.genome);
        }
    }
}
