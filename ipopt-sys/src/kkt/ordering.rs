//! Fill-reducing ordering for Ipopt's KKT matrices: AMD, then every node with a
//! zero diagonal (the constraint rows when δ_c = 0) placed right after a
//! primal neighbour matched to it, so that an LDLᵀ with 1×1 pivots in that
//! order has no structurally zero pivot.

/// Symmetric pattern of one matrix, both triangles, no diagonal, 0-based.
pub(crate) struct Graph {
    pub(crate) ptr: Vec<usize>,
    pub(crate) adj: Vec<usize>,
}

impl Graph {
    /// From the triangle entries (row, col); duplicates and diagonal allowed.
    pub(crate) fn from_entries(n: usize, entries: &[(usize, usize)]) -> Graph {
        let mut count = vec![0usize; n + 1];
        for &(i, j) in entries {
            if i != j {
                count[i] += 1;
                count[j] += 1;
            }
        }
        let mut ptr = vec![0usize; n + 1];
        for v in 0..n {
            ptr[v + 1] = ptr[v] + count[v];
        }
        let mut next = ptr.clone();
        let mut adj = vec![0usize; ptr[n]];
        for &(i, j) in entries {
            if i != j {
                adj[next[i]] = j;
                next[i] += 1;
                adj[next[j]] = i;
                next[j] += 1;
            }
        }
        // Sorted, duplicate-free lists (AMD accepts jumbled input, but the
        // fix-up below and the tests read them too).
        let mut out_ptr = vec![0usize; n + 1];
        let mut out = Vec::with_capacity(adj.len());
        for v in 0..n {
            let list = &mut adj[ptr[v]..ptr[v + 1]];
            list.sort_unstable();
            let mut last = usize::MAX;
            for &u in list.iter() {
                if u != last {
                    out.push(u);
                    last = u;
                }
            }
            out_ptr[v + 1] = out.len();
        }
        Graph {
            ptr: out_ptr,
            adj: out,
        }
    }

    pub(crate) fn neighbours(&self, v: usize) -> &[usize] {
        &self.adj[self.ptr[v]..self.ptr[v + 1]]
    }

    fn len(&self) -> usize {
        self.ptr.len() - 1
    }
}

/// Approximate minimum degree (SuiteSparse AMD, via the `amd` crate) on the
/// graph; `None` if AMD rejects it (it cannot for a valid graph).
fn amd_order(g: &Graph) -> Option<Vec<usize>> {
    let n = g.len();
    // AMD wants the diagonal-free pattern in CSC; the graph is symmetric.
    let ap: Vec<i64> = g.ptr.iter().map(|&p| p as i64).collect();
    let ai: Vec<i64> = g.adj.iter().map(|&i| i as i64).collect();
    let control = amd::Control::default();
    let (p, _, _) = amd::order(n as i64, &ap, &ai, &control).ok()?;
    Some(p.into_iter().map(|v| v as usize).collect())
}

/// Elimination order (new position → node). `zero_diagonal[v]` marks nodes
/// with a zero diagonal (constraint rows with δ_c = 0). Each is matched to a
/// distinct neighbour with a nonzero diagonal (a maximum bipartite matching
/// that prefers neighbours early in AMD's order) and placed right after it:
/// then every leading block of the ordered KKT matrix has as many primal as
/// constraint rows with a perfect matching between them, so no pivot is
/// structurally zero. Merely "after some neighbour" is not enough: two
/// constraints that share their only eliminated neighbour give an exact
/// zero pivot (measured on P0's KKT matrices). Unmatched zero-diagonal nodes
/// (a structurally rank-deficient Jacobian) go last.
pub(crate) fn kkt_order(g: &Graph, zero_diagonal: &[bool]) -> Option<Vec<usize>> {
    let n = g.len();
    let amd = amd_order(g)?;
    let mut rank = vec![0usize; n];
    for (r, &v) in amd.iter().enumerate() {
        rank[v] = r;
    }
    let partner = match_zero_diagonal(g, zero_diagonal, &rank);
    let mut order = Vec::with_capacity(n);
    for &v in &amd {
        if zero_diagonal[v] {
            continue;
        }
        order.push(v);
        if partner[v] != usize::MAX {
            order.push(partner[v]);
        }
    }
    let mut matched = vec![false; n];
    for &c in partner.iter().filter(|&&c| c != usize::MAX) {
        matched[c] = true;
    }
    let mut unmatched: Vec<usize> = (0..n)
        .filter(|&v| zero_diagonal[v] && !matched[v])
        .collect();
    unmatched.sort_by_key(|&v| rank[v]);
    order.extend(unmatched);
    debug_assert_eq!(order.len(), n);
    Some(order)
}

/// partner[p] = the zero-diagonal node matched to nonzero-diagonal node p,
/// or usize::MAX. Kuhn's augmenting paths, constraints taken in the AMD rank
/// of their earliest neighbour, neighbours tried in AMD order.
fn match_zero_diagonal(g: &Graph, zero: &[bool], rank: &[usize]) -> Vec<usize> {
    let n = g.len();
    let mut partner = vec![usize::MAX; n];
    let mut options: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut constraints = Vec::new();
    for v in (0..n).filter(|&v| zero[v]) {
        let mut list: Vec<usize> = g
            .neighbours(v)
            .iter()
            .copied()
            .filter(|&u| !zero[u])
            .collect();
        list.sort_by_key(|&u| rank[u]);
        if !list.is_empty() {
            constraints.push(v);
        }
        options[v] = list;
    }
    constraints.sort_by_key(|&v| rank[options[v][0]]);
    let mut visited = vec![usize::MAX; n];
    for &c in &constraints {
        augment(c, c, &options, &mut partner, &mut visited);
    }
    partner
}

/// One augmenting-path search from constraint `start` (iterative DFS).
fn augment(
    start: usize,
    stamp: usize,
    options: &[Vec<usize>],
    partner: &mut [usize],
    visited: &mut [usize],
) -> bool {
    // Stack of (constraint, next option index); path of primal nodes taken.
    let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
    let mut path: Vec<usize> = Vec::new();
    while let Some(&mut (c, ref mut next)) = stack.last_mut() {
        if *next == options[c].len() {
            stack.pop();
            path.pop();
            continue;
        }
        let p = options[c][*next];
        *next += 1;
        if visited[p] == stamp {
            continue;
        }
        visited[p] = stamp;
        path.push(p);
        if partner[p] == usize::MAX {
            // Flip the path: each constraint on the stack takes its primal.
            for (level, &(c, _)) in stack.iter().enumerate() {
                partner[path[level]] = c;
            }
            return true;
        }
        stack.push((partner[p], 0));
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every leading set of the order holds at least as many nonzero- as
    /// zero-diagonal nodes, each zero one after a distinct neighbour.
    fn assert_matched_prefixes(g: &Graph, zero: &[bool], order: &[usize]) {
        let mut sorted = order.to_vec();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..zero.len()).collect::<Vec<_>>());
        let mut seen = vec![false; zero.len()];
        let (mut primal, mut dual) = (0, 0);
        for &v in order {
            if zero[v] {
                assert!(g.neighbours(v).iter().any(|&u| seen[u]), "{order:?}");
                dual += 1;
            } else {
                primal += 1;
            }
            assert!(dual <= primal, "{order:?}");
            seen[v] = true;
        }
    }

    #[test]
    fn zero_diagonal_nodes_follow_a_neighbour() {
        // A path x0 - c1 - x2 - c3 with zero diagonals on c1 and c3.
        let g = Graph::from_entries(4, &[(1, 0), (2, 1), (3, 2), (0, 0), (2, 2)]);
        let zero = [false, true, false, true];
        assert_matched_prefixes(&g, &zero, &kkt_order(&g, &zero).unwrap());
    }

    #[test]
    fn two_constraints_never_share_their_only_eliminated_neighbour() {
        // c1 touches x0 only; c2 touches x0 and x3: c2 must wait for x3.
        let g = Graph::from_entries(4, &[(1, 0), (2, 0), (3, 2)]);
        let zero = [false, true, true, false];
        let order = kkt_order(&g, &zero).unwrap();
        assert_matched_prefixes(&g, &zero, &order);
        let pos = |v: usize| order.iter().position(|&u| u == v).unwrap();
        assert!(pos(2) > pos(3), "{order:?}");
    }
}
