use cableloop::scene::Scene;
use cableloop::solvers::{approach1, approach2};
use nalgebra::Vector2;
fn main() {
    let sc = Scene::load("scenes/cirp2018.toml").unwrap();
    for v in &sc.path.via_b {
        for dt in [0.0, 20.0, 40.0] {
            let eq = approach1::solve(&sc.robot, v, dt).unwrap();
            let a2 = approach2::solve(&sc.robot, v, dt).unwrap();
            println!("V {:?} dt {dt}", v.as_slice());
            for e in &eq { println!("   A1 th {:9.4} t {:?} taut {} stable {} res {:.1e} mineig {:.3}", e.theta.to_degrees(), e.tensions.iter().map(|t| (t*100.0).round()/100.0).collect::<Vec<_>>(), e.taut, e.stable, e.residual, e.hessian_min_eig); }
            println!("   A2 roots {:?}", a2.roots.iter().map(|r| (r.theta.to_degrees()*1e4).round()/1e4).collect::<Vec<_>>());
        }
    }
    let p = Vector2::new(0.3, 0.5);
    let k = 200000; let t0 = std::time::Instant::now();
    let mut n = 0; for _ in 0..k/100 { n += approach1::solve(&sc.robot, &p, 20.0).unwrap().len(); }
    println!("a1 {:.2} us/pose ({n})", t0.elapsed().as_secs_f64()*1e6/(k/100) as f64);
    let t0 = std::time::Instant::now();
    for _ in 0..k { n += approach2::solve(&sc.robot, &p, 20.0).unwrap().roots.len(); }
    println!("a2 {:.2} us/pose ({n})", t0.elapsed().as_secs_f64()*1e6/k as f64);
}
