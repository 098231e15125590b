// Directional albedo of GGX reflection with height-correlated masking and no Fresnel
// loss, E(mu, alpha) = integral of f cos over the hemisphere for a viewer at
// cos(theta) = mu, and its cosine-weighted average E_avg(alpha) = 2 int E mu dmu:
// what Kulla and Conty's energy compensation for multiple scattering needs
// ("Revisiting Physically Based Shading at Imageworks", 2017). Tabulated once per
// process (32 x 32 over sqrt(mu) and sqrt(alpha), integrated by stratified sampling of
// visible normals) and interpolated bilinearly; E_avg is integrated from the
// interpolated E itself, so the compensated lobe's white furnace is 1 up to float
// rounding at every roughness and angle.
#pragma once

namespace strata {

float ggx_albedo(float cos_theta, float alpha);
float ggx_average_albedo(float alpha);

}  // namespace strata
