//! A fixed orthographic camera per scene.

use smolpbd::scenes::Scene;

/// An orthographic camera: the world is turned by `yaw` about y, then
/// tilted by `pitch` about x (positive looks down from above), and the
/// point `center` lands in the middle of the panel. View x is right, y up,
/// z towards the viewer.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// Rotation about the world y axis, rad.
    pub yaw: f64,
    /// Tilt about the view x axis, rad.
    pub pitch: f64,
    /// World point at the panel centre, m.
    pub center: [f64; 3],
    /// World width (and height) covered by a panel, m.
    pub span: f64,
    /// Half-size of the square drawn for each infinite plane, m.
    pub plane_half: f64,
}

impl Camera {
    /// The camera each scene is drawn from.
    pub fn for_scene(scene: Scene) -> Self {
        let deg = |d: f64| d.to_radians();
        match scene {
            // Side view: the chain swings in the x–y plane.
            Scene::Chain => Camera { yaw: 0.0, pitch: 0.0, center: [0.0, 2.5, 0.0], span: 6.8, plane_half: 3.0 },
            Scene::Cloth => {
                Camera { yaw: deg(35.0), pitch: deg(25.0), center: [0.0, 0.4, 0.0], span: 2.4, plane_half: 1.0 }
            }
            Scene::Pour => {
                Camera { yaw: deg(25.0), pitch: deg(20.0), center: [0.0, 0.55, 0.0], span: 1.9, plane_half: 0.5 }
            }
            Scene::SoftBlock => {
                Camera { yaw: deg(20.0), pitch: deg(15.0), center: [0.0, 0.5, 0.0], span: 1.6, plane_half: 0.6 }
            }
            // Side view: the pendulums swing in the x–y plane.
            Scene::Cradle => Camera { yaw: 0.0, pitch: 0.0, center: [0.0, 0.65, 0.0], span: 1.3, plane_half: 1.0 },
            Scene::Spin => {
                Camera { yaw: deg(30.0), pitch: deg(20.0), center: [0.0, 1.0, 0.0], span: 1.4, plane_half: 0.5 }
            }
            Scene::CapsuleChain => {
                Camera { yaw: 0.0, pitch: 0.0, center: [0.0, 4.0, 0.0], span: 13.0, plane_half: 3.0 }
            }
            Scene::Door => {
                Camera { yaw: deg(-35.0), pitch: deg(30.0), center: [0.2, 1.0, 0.3], span: 3.2, plane_half: 1.2 }
            }
            Scene::Drop => {
                Camera { yaw: deg(15.0), pitch: deg(15.0), center: [0.0, 0.8, 0.0], span: 2.4, plane_half: 1.2 }
            }
            Scene::ClothBar => {
                Camera { yaw: deg(30.0), pitch: deg(15.0), center: [0.0, 3.4, 0.0], span: 2.0, plane_half: 1.0 }
            }
            Scene::Stack => {
                Camera { yaw: deg(25.0), pitch: deg(10.0), center: [0.0, 2.5, 0.0], span: 6.0, plane_half: 1.5 }
            }
            Scene::Pyramid => {
                Camera { yaw: deg(15.0), pitch: deg(10.0), center: [0.0, 2.5, 0.0], span: 6.5, plane_half: 3.0 }
            }
            Scene::Bin => {
                Camera { yaw: deg(30.0), pitch: deg(35.0), center: [0.0, 0.7, 0.0], span: 2.8, plane_half: 1.0 }
            }
            // Along the row from the side, a little from above.
            Scene::Dominoes => {
                Camera { yaw: deg(-20.0), pitch: deg(25.0), center: [4.2, 0.4, 0.0], span: 10.0, plane_half: 5.0 }
            }
            Scene::ClothBox => {
                Camera { yaw: deg(30.0), pitch: deg(25.0), center: [1.0, 0.5, 0.0], span: 3.6, plane_half: 2.0 }
            }
            Scene::PyramidLarge => {
                Camera { yaw: deg(10.0), pitch: deg(5.0), center: [0.0, 7.5, 0.0], span: 17.0, plane_half: 8.0 }
            }
        }
    }
    /// World point → view coordinates (x right, y up, z towards the viewer).
    pub fn view(&self, p: [f64; 3]) -> [f64; 3] {
        let d = [p[0] - self.center[0], p[1] - self.center[1], p[2] - self.center[2]];
        let (sy, cy) = self.yaw.sin_cos();
        // About y: x' = x cos + z sin, z' = −x sin + z cos.
        let (x1, z1) = (d[0] * cy + d[2] * sy, -d[0] * sy + d[2] * cy);
        let (sp, cp) = self.pitch.sin_cos();
        // About x: +y tips towards the viewer for a positive pitch.
        let (y2, z2) = (d[1] * cp - z1 * sp, d[1] * sp + z1 * cp);
        [x1, y2, z2]
    }
}
