//! `groups.order` lists groups out of hierarchy order: the controller only compares keys, so the
//! run equals the one of the sorted scene, number for number.

use swarmseg::swarmseg_sim::{run_scene, Scene};

fn summary_without_wall(scene: &Scene) -> serde_json::Value {
    let mut v = serde_json::to_value(run_scene(scene).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("wall_s");
    v.as_object_mut().unwrap().remove("scene");
    v
}

#[test]
fn out_of_order_listing_equals_sorted_scene() {
    let sorted = Scene::from_toml_str(
        "dim = 2\nseed = 4\nsteps = 12000\n[curve]\nkind = \"line\"\n\
         [groups]\nsizes = [3, 5, 2]\nnames = [\"low\", \"mid\", \"high\"]\n\
         [init]\nhalf_extent = [1.5, 1.5]\n",
    )
    .unwrap();
    // Same groups listed high, low, mid with sparse, negative keys.
    let shuffled = Scene::from_toml_str(
        "dim = 2\nseed = 4\nsteps = 12000\n[curve]\nkind = \"line\"\n\
         [groups]\nsizes = [2, 3, 5]\nnames = [\"high\", \"low\", \"mid\"]\norder = [40, -7, 3]\n\
         [init]\nhalf_extent = [1.5, 1.5]\n",
    )
    .unwrap();
    let names: Vec<_> = shuffled.groups().iter().map(|g| g.name.as_str()).collect();
    assert_eq!(names, ["low", "mid", "high"], "resolved in hierarchy order");
    let a = summary_without_wall(&sorted);
    let b = summary_without_wall(&shuffled);
    assert_eq!(a, b);
    assert_eq!(a["segregated"], true);
    assert_eq!(a["ranks_correct"], true);
}

#[test]
fn explicit_positions_follow_their_group() {
    let shuffled = Scene::from_toml_str(
        "dim = 2\n[curve]\nkind = \"line\"\n[groups]\nsizes = [1, 2]\norder = [1, 0]\n\
         [init]\nkind = \"explicit\"\npositions = [[9.0, 9.0], [0.0, 0.0], [0.5, 0.0]]\n",
    )
    .unwrap();
    let p = shuffled.initial_positions().unwrap();
    assert_eq!(p, vec![vec![0.0, 0.0], vec![0.5, 0.0], vec![9.0, 9.0]]);
    assert_eq!(shuffled.hierarchy_keys(), vec![0, 0, 1]);
}
