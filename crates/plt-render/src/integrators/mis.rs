//! Multiple importance sampling weights (Veach 1997, ch. 9).

/// The power heuristic (β = 2) weight of a strategy with density `a` against one with density `b`.
#[inline]
pub fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2.is_infinite() {
        return 1.0;
    }
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_of_two_strategies_sum_to_one() {
        for (a, b) in [(1.0f32, 2.0f32), (0.3, 0.0), (5.0, 5.0), (1e-20, 1e-20)] {
            let s = power_heuristic(a, b) + power_heuristic(b, a);
            assert!(
                (s - 1.0).abs() < 1e-6 || (a == 0.0 && b == 0.0),
                "{a} {b}: {s}"
            );
        }
        assert_eq!(power_heuristic(f32::INFINITY, 1.0), 1.0);
        assert_eq!(power_heuristic(0.0, 0.0), 0.0);
        assert!((power_heuristic(1.0, 2.0) - 0.2).abs() < 1e-7);
    }
}
