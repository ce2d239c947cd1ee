//! Local ENU positions as GPS coordinates around the home: the azimuthal
//! equidistant projection on a sphere of radius [`EARTH_RADIUS_M`], the one
//! PX4's EKF2 uses for its local frame (`MapProjection`), so PX4's local
//! position of a GPS fix is the plant's position relative to PX4's origin.
//!
//! Pressure follows the International Standard Atmosphere, as PX4 converts
//! it back to altitude (`SENS_BARO_QNH` 1013.25 hPa).

use nalgebra::Vector3;

use super::config::HomeConfig;

/// Earth radius of PX4's map projection (m, `CONSTANTS_RADIUS_OF_EARTH`).
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// Latitude and longitude (deg) and altitude (m, AMSL) of a point `enu` (m)
/// from the home.
pub fn global_from_local(home: &HomeConfig, enu: &Vector3<f64>) -> (f64, f64, f64) {
    let (lat0, lon0) = (home.latitude_deg.to_radians(), home.longitude_deg.to_radians());
    let x = enu.y / EARTH_RADIUS_M;
    let y = enu.x / EARTH_RADIUS_M;
    let c = (x * x + y * y).sqrt();
    let (lat, lon) = if c > 0.0 {
        let (sin_c, cos_c) = c.sin_cos();
        let lat = (cos_c * lat0.sin() + x * sin_c * lat0.cos() / c).asin();
        let lon = lon0 + (y * sin_c).atan2(c * lat0.cos() * cos_c - x * lat0.sin() * sin_c);
        (lat, lon)
    } else {
        (lat0, lon0)
    };
    (lat.to_degrees(), lon.to_degrees(), home.altitude_m + enu.z)
}

/// ENU position (m) of a point at `lat_deg`, `lon_deg`, `alt_m` from the home
/// (PX4's `MapProjection::project`, the inverse of [`global_from_local`]).
pub fn local_from_global(home: &HomeConfig, lat_deg: f64, lon_deg: f64, alt_m: f64) -> Vector3<f64> {
    let (lat0, lon0) = (home.latitude_deg.to_radians(), home.longitude_deg.to_radians());
    let (lat, lon) = (lat_deg.to_radians(), lon_deg.to_radians());
    let cos_d_lon = (lon - lon0).cos();
    let arg = (lat0.sin() * lat.sin() + lat0.cos() * lat.cos() * cos_d_lon).clamp(-1.0, 1.0);
    let c = arg.acos();
    let k = if c.abs() > 0.0 { c / c.sin() } else { 1.0 };
    let north = k * (lat0.cos() * lat.sin() - lat0.sin() * lat.cos() * cos_d_lon) * EARTH_RADIUS_M;
    let east = k * lat.cos() * (lon - lon0).sin() * EARTH_RADIUS_M;
    Vector3::new(east, north, alt_m - home.altitude_m)
}

/// Static pressure (hPa) at `altitude_m` AMSL in the standard atmosphere.
pub fn pressure_hpa(altitude_m: f64) -> f64 {
    1013.25 * (1.0 - 2.255_77e-5 * altitude_m).powf(5.255_88)
}

/// Temperature (deg C) at `altitude_m` AMSL in the standard atmosphere.
pub fn temperature_c(altitude_m: f64) -> f64 {
    15.0 - 0.0065 * altitude_m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zurich() -> HomeConfig {
        HomeConfig { latitude_deg: 47.397742, longitude_deg: 8.545594, altitude_m: 488.0 }
    }

    #[test]
    fn one_degree_of_latitude_is_an_arc_of_the_sphere() {
        let home = zurich();
        let north = EARTH_RADIUS_M * 1f64.to_radians();
        let (lat, lon, _) = global_from_local(&home, &Vector3::new(0.0, north, 0.0));
        assert!((lat - (home.latitude_deg + 1.0)).abs() < 1e-9 && (lon - home.longitude_deg).abs() < 1e-9);
    }

    #[test]
    fn projection_round_trips() {
        let home = zurich();
        for p in [Vector3::new(12.0, -7.5, 3.0), Vector3::new(-150.0, 80.0, -2.0), Vector3::zeros()] {
            let (lat, lon, alt) = global_from_local(&home, &p);
            assert!((local_from_global(&home, lat, lon, alt) - p).norm() < 1e-6);
        }
    }

    #[test]
    fn standard_atmosphere_at_sea_level_and_at_11_km() {
        assert!((pressure_hpa(0.0) - 1013.25).abs() < 1e-9);
        // ISA tropopause: 226.32 hPa at 11 000 m, 216.65 K.
        assert!((pressure_hpa(11_000.0) - 226.32).abs() < 0.1);
        assert!((temperature_c(11_000.0) + 56.5).abs() < 1e-9);
    }
}
