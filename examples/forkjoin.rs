use rayon::prelude::*;
fn main() {
    for threads in [1, 2] {
        gbpm::parallel::run_in_pool(threads, || {
            let mut v = vec![0u64; 4096];
            let t = std::time::Instant::now();
            let n = 100_000;
            for _ in 0..n {
                v.par_chunks_mut(1024).for_each(|c| c[0] += 1);
            }
            println!(
                "{threads} threads: {:.2} us per region",
                t.elapsed().as_secs_f64() / n as f64 * 1e6
            );
            let t = std::time::Instant::now();
            for _ in 0..n {
                rayon::join(|| v[0] += 0, || ());
            }
            println!(
                "{threads} threads: {:.2} us per join",
                t.elapsed().as_secs_f64() / n as f64 * 1e6
            );
        });
    }
}
