#pragma once
// The Portuguese report (--lang pt): every English text of the report with its translation, in
// the terms of Portuguese photogrammetry: POE, POI, fotocoordenadas,
// coordenadas geodésicas locais, ressecção espacial, método paramétrico.

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <unordered_map>

#include "text.hpp"

namespace resect {

/// {English, Portuguese}: the same printf conversions in the same order (tests/cli checks it).
inline const char* const kPortuguese[][2] = {
    {"  distortion                    K1 = %.6g, K2 = %.6g, K3 = %.6g, P1 = %.6g, P2 = %.6g, B1 = "
     "%.6g, B2 = %.6g\n",
     "  distorção                     K1 = %.6g, K2 = %.6g, K3 = %.6g, P1 = %.6g, P2 = %.6g, B1 = "
     "%.6g, B2 = %.6g\n"},
    {"  camera model                  %s (COLMAP's pixels: the centre of the top-left pixel "
     "at (0.5, 0.5))\n",
     "  modelo de câmera              %s (pixels do COLMAP: o centro do pixel superior "
     "esquerdo em (0,5; 0,5))\n"},
    {"  camera model                  %s (OpenCV's pixels: the centre of the top-left pixel "
     "at (0, 0))\n",
     "  modelo de câmera              %s (pixels do OpenCV: o centro do pixel superior "
     "esquerdo em (0, 0))\n"},
    {"  pixel coordinates             image %g × %g px of %g mm; σ and rows in px\n",
     "  coordenadas em pixels         imagem de %g × %g px de %g mm; σ e linhas em px\n"},
    {"  own std devs of (x, y)        %d point(s)\n",
     "  desvios-padrão próprios (x, y) %d ponto(s)\n"},
    {"  weighted ground control       %d point(s); default σX σY σZ = %g %g %g m\n",
     "  pontos de apoio ponderados    %d ponto(s); σX σY σZ padrão = %g %g %g m\n"},
    {"  priors (± σ)                 ", "  injunções a priori (± σ)     "},
    {"  fixed at the approximation   ", "  fixos no valor aproximado    "},
    {"  self-calibration of          ", "  autocalibração de            "},
    {"  check points                  %zu (not adjusted); points off: %zu\n",
     "  pontos de verificação         %zu (não ajustados); pontos desativados: %zu\n"},
    {"\nAdjusted interior orientation (± %s; %s)\n",
     "\nPOI ajustados: parâmetros de orientação interior (± %s; %s)\n"},
    {"a-posteriori standard deviation", "desvio-padrão a posteriori"},
    {"a-priori standard deviation σ0²·N⁻¹: without redundancy the data cannot show their own "
     "precision",
     "desvio-padrão a priori σ0²·N⁻¹: sem redundância os dados não mostram a própria precisão"},
    {"f x0 y0 in mm, the camera model's fy/fx and coefficients unitless",
     "f x0 y0 em mm, fy/fx e os coeficientes do modelo de câmera sem unidade"},
    {"mm, mm⁻², ...", "mm, mm⁻², ..."},
    {"\nCorrelations of all adjusted parameters\n",
     "\nCorrelações de todos os parâmetros ajustados\n"},
    {"\nWeighted ground points: adjusted [m], v = adjusted − observed [m], σ a posteriori [m]\n",
     "\nPontos de apoio ponderados (coordenadas geodésicas locais): ajustadas [m], v = ajustada − "
     "observada [m], σ a posteriori [m]\n"},
    {"\nCheck points (not adjusted): d = projected − measured [mm]",
     "\nPontos de verificação (não ajustados): d = projetada − medida [mm]"},
    {" and [px]", " e [px]"},
    {"  RMS: x %.4f mm, y %.4f mm over %zu check point(s)",
     "  EMQ: x %.4f mm, y %.4f mm em %zu ponto(s) de verificação"},
    {"\nPriors: v = adjusted − prior, w = v/σ_v\n",
     "\nInjunções a priori: v = ajustado − a priori, w = v/σ_v\n"},
    {"  test of the priors against the image data: T = %.4f, χ²(%d) bound %.3f: %s\n",
     "  teste das injunções contra as fotocoordenadas: T = %.4f, limite χ²(%d) %.3f: %s\n"},
    {"passed", "não rejeitado"},
    {"FAILED (the prior disagrees with the image data)",
     "REJEITADO (a injunção discorda das fotocoordenadas)"},
    {"\nQuality control\n", "\nControle de qualidade\n"},
    {"  global test: vᵀPv/σ0² = %.4f, χ²(%d) bounds at α = %g: [%.3f, %.3f]: %s\n",
     "  teste global: vᵀPv/σ0² = %.4f, limites χ²(%d) com α = %g: [%.3f, %.3f]: %s\n"},
    {"FAILED", "REJEITADO"},
    {"  global test: no redundancy, nothing to test\n",
     "  teste global: sem redundância, nada a testar\n"},
    {"  global test: not made: no a-priori σ was given (`sigma`), so vᵀPv has no expected "
     "value; the observations are tested by τ, with the data's own σ̂0\n",
     "  teste global: não realizado: nenhum σ a priori foi dado (`sigma`), então vᵀPv não tem "
     "valor esperado; as observações são testadas por τ, com o σ̂0 dos próprios dados\n"},
    {"  %s-test of every observation: critical value %.3f (α0 = %g); minimal detectable bias with "
     "δ0 = %.4f (β = %g)\n",
     "  teste %s de cada observação: valor crítico %.3f (α0 = %g); mínimo erro detectável com δ0 = "
     "%.4f (β = %g)\n"},
    {"Pope's τ", "τ de Pope"},
    {"Baarda's w", "w de Baarda"},
    {"  weight", "  peso"},
    {"  <- beyond critical", "  <- além do crítico"},
    {"  %-12s  removed: v = (%.4f, %.4f) mm%s from the final orientation%s\n",
     "  %-12s  removido: v = (%.4f, %.4f) mm%s pela orientação final%s\n"},
    {" = (%.2f, %.2f) px", " = (%.2f, %.2f) px"},
    {"  a-priori std dev of (x, y)    σx = %.3f px, σy = %.3f px (%.5f mm, %.5f mm; σ0 = 1)\n",
     "  desvio-padrão a priori (x, y) σx = %.3f px, σy = %.3f px (%.5f mm, %.5f mm; σ0 = 1)\n"},
    {"  (r: redundancy number; ∇: minimal detectable bias; ext: the largest effect of an "
     "undetected ∇ on a parameter, in units of its a-priori σ)\n",
     "  (r: número de redundância; ∇: mínimo erro detectável; ext: o maior efeito de um ∇ não "
     "detectado sobre um parâmetro, em unidades do seu σ a priori)\n"},
    {"  (r: redundancy number; ∇: minimal detectable bias with σ̂0 for the unknown σ; ext: the "
     "largest effect of an undetected ∇ on a parameter, in units of its a-posteriori σ)\n",
     "  (r: número de redundância; ∇: mínimo erro detectável com σ̂0 no lugar do σ desconhecido; "
     "ext: o maior efeito de um ∇ não detectado sobre um parâmetro, em unidades do seu σ a "
     "posteriori)\n"},
    {"  no observation can be tested (every redundancy number is 0): a blunder would go "
     "unnoticed\n",
     "  nenhuma observação pode ser testada (todo número de redundância é 0): um erro grosseiro "
     "passaria despercebido\n"},
    {"  no observation beyond the critical value; the largest |%s| is %.3f (point %s, %s)\n",
     "  nenhuma observação além do valor crítico; o maior |%s| é %.3f (ponto %s, %s)\n"},
    {"  %zu point(s) beyond the critical value: a blunder is likely; try --snooping or --robust\n",
     "  %zu ponto(s) além do valor crítico: provável erro grosseiro; tente --snooping ou "
     "--robust\n"},
    {"  high correlation ρ(%s, %s) = %.4f: ", "  correlação alta ρ(%s, %s) = %.4f: "},
    {"Data snooping", "Detecção de erros grosseiros (data snooping)"},
    {"Robust estimation", "Estimação robusta"},
    {"  removed point %s: %s_%s = %.3f\n", "  ponto %s removido: %s_%s = %.3f\n"},
    {"  rejected point %s: %s_%s = %.3f\n", "  ponto %s rejeitado: %s_%s = %.3f\n"},
    {"  weight function %s, c = %g (in units of σ)\n",
     "  função de peso %s, c = %g (em unidades de σ)\n"},
    {" after %d iteration", " após %d iteração"},
    {" after %d iterations", " após %d iterações"},
    {"\nHeading, pitch, roll (yaw-pitch-roll z-y-x of the camera as a vehicle: forward = image "
     "+y,\n  right = image +x, down = the viewing direction; ground frame taken as "
     "east-north-up)\n",
     "\nRumo, arfagem, rolamento (yaw-pitch-roll z-y-x da câmara como veículo: frente = +y da "
     "imagem,\n  direita = +x da imagem, baixo = a direção de visada; referencial do terreno "
     "tomado como leste-norte-cima)\n"},
    {"heading", "rumo     "},
    {"pitch  ", "arfagem  "},
    {"roll   ", "rolamento"},
    {" - space resection by the parametric method (Gauss-Markov, La = F(Xa))\n\n",
     " - ressecção espacial pelo método paramétrico (Gauss-Markov, La = F(Xa))\n\n"},
    {"WARNING: the global test fails: vᵀPv/σ0² = %.4f is outside [%.3f, %.3f] (χ²(%d), α = %g): "
     "%s\n\n",
     "ATENÇÃO: o teste global é reprovado: vᵀPv/σ0² = %.4f está fora de [%.3f, %.3f] (χ²(%d), α = "
     "%g): %s\n\n"},
    {"the residuals are larger than σ predicts (a blunder, or σ too small)",
     "os resíduos são maiores do que σ prevê (um erro grosseiro, ou σ pequeno demais)"},
    {"the residuals are smaller than σ predicts (σ too large?)",
     "os resíduos são menores do que σ prevê (σ grande demais?)"},
    {"Input: ", "Dados: "},
    {"  principal distance f          %.3f mm\n", "  distância focal f             %.3f mm\n"},
    {"  principal point x0, y0        %.3f mm, %.3f mm\n",
     "  ponto principal x0, y0        %.3f mm, %.3f mm\n"},
    {"  a-priori std dev of (x, y)    σx = %.3f mm, σy = %.3f mm (σ0 = 1)\n",
     "  desvio-padrão a priori (x, y) σx = %.3f mm, σy = %.3f mm (σ0 = 1)\n"},
    {"  a-priori std dev of (x, y)    none given: unit weights, the precision is relative\n",
     "  desvio-padrão a priori (x, y) não dado: pesos unitários, a precisão é relativa\n"},
    {"  a-priori std dev of (x, y)    each point's own (sx sy columns)\n",
     "  desvio-padrão a priori (x, y) o de cada ponto (colunas sx sy)\n"},
    {"  control points                %zu", "  pontos de apoio               %zu"},
    {", %zu after data snooping", ", %zu após a detecção de erros grosseiros (data snooping)"},
    {", %zu after robust estimation", ", %zu após a estimação robusta"},
    {" (n = %d observations, u = %d unknowns, redundancy r = %d)\n",
     " (n = %d observações, u = %d incógnitas, redundância r = %d)\n"},
    {"given", "dada"},
    {"closed-form start (P3P + RANSAC), none given", "solução direta (P3P + RANSAC), nenhuma dada"},
    {"the prior (none given)", "as injunções a priori (nenhuma dada)"},
    {"closed-form start, after the given one failed", "solução direta, após falhar a dada"},
    {"  approximation                 %s\n", "  aproximação dos POE           %s\n"},
    {"  stopping rule                 |dX0|,|dY0|,|dZ0| <= %g m and |dω|,|dφ|,|dκ| <= %s (at most "
     "%d iterations)\n\n",
     "  critério de parada            |dX0|,|dY0|,|dZ0| <= %g m e |dω|,|dφ|,|dκ| <= %s (no máximo "
     "%d iterações)\n\n"},
    {"  (interior parameters: each correction moves the image by <= %g mm)\n\n",
     "  (parâmetros interiores: cada correção move a imagem <= %g mm)\n\n"},
    {"Iterations: corrections dX0 dY0 dZ0 [m], dω dφ dκ [%s]; vᵀPv after each correction\n",
     "Iterações: correções dX0 dY0 dZ0 [m], dω dφ dκ [%s]; vᵀPv após cada correção\n"},
    {"\nStatus: ", "\nEstado: "},
    {"Note: ", "Nota: "},
    {"\nAdjusted exterior orientation (no redundancy and no sigma: no standard deviation can be "
     "given)\n",
     "\nPOE ajustados: parâmetros de orientação exterior (sem redundância e sem sigma: nenhum "
     "desvio-padrão pode ser dado)\n"},
    {"\nAdjusted exterior orientation (± a-priori standard deviation σ0²·N⁻¹: without redundancy "
     "the data cannot show their own precision)\n",
     "\nPOE ajustados: parâmetros de orientação exterior (± desvio-padrão a priori σ0²·N⁻¹: sem "
     "redundância os dados não podem "
     "mostrar a própria precisão)\n"},
    {"  no redundancy (r = 0): the data cannot show their own precision, nor a blunder; nothing "
     "is tested\n",
     "  sem redundância (r = 0): os dados não podem mostrar a própria precisão, nem um erro "
     "grosseiro; nada é testado\n"},
    {"\nNOT USABLE (see the status): the converged estimate, shown to explain the status, not to "
     "be used\n",
     "\nNÃO UTILIZÁVEL (ver o estado): a estimativa convergida, mostrada para explicar o estado, "
     "não para ser usada\n"},
    {"\nAdjusted exterior orientation (± a-posteriori standard deviation)\n",
     "\nPOE ajustados: parâmetros de orientação exterior (± desvio-padrão a posteriori)\n"},
    {"(fixed)", "(fixo)"},
    {"  alternative %zu: X0 = %.4f m, Y0 = %.4f m, Z0 = %.4f m, ω = %s, φ = %s, κ = %s, vᵀPv = "
     "%.6g\n",
     "  alternativa %zu: X0 = %.4f m, Y0 = %.4f m, Z0 = %.4f m, ω = %s, φ = %s, κ = %s, vᵀPv = "
     "%.6g\n"},
    {"\nVariance factor\n", "\nFator de variância\n"},
    {"  vᵀPv = %s, redundancy r = n − u = %d\n", "  vᵀPv = %s, redundância r = n − u = %d\n"},
    {"  σ̂0² = vᵀPv / r = %s (σ̂0 = %s)\n", "  σ̂0² = vᵀPv / r = %s (σ̂0 = %s)\n"},
    {"  σ̂0² undefined: no redundancy\n", "  σ̂0² indefinido: sem redundância\n"},
    {"\nStandard deviations\n", "\nDesvios-padrão\n"},
    {"              a posteriori (σ̂0²·N⁻¹)    a priori (σ0²·N⁻¹, σ0 = 1)\n",
     "              a posteriori (σ̂0²·N⁻¹)    a priori (σ0²·N⁻¹, σ0 = 1)\n"},
    {"  (no sigma given: the a-priori column assumes σ = 1 mm and is not meaningful)\n",
     "  (sem sigma: a coluna a priori supõe σ = 1 mm e não tem significado)\n"},
    {"\nCorrelation matrix\n", "\nMatriz de correlação\n"},
    {"\nResiduals v = F(Xa) − Lb and adjusted photo coordinates [mm]",
     "\nResíduos v = F(Xa) − Lb e fotocoordenadas ajustadas [mm]"},
    {"; v in pixels (column, row)", "; v em pixels (coluna, linha)"},
    {"  id                 x          y         vx         vy      x adj      y adj",
     "  ponto              x          y         vx         vy      x aj.      y aj."},
    {"\n==== Summary: %zu images, %d usable ====\n",
     "\n==== Resumo: %zu imagens, %d utilizáveis ====\n"},
    {"  (σ̂0: a-posteriori std dev of unit weight; X0 Y0 Z0 [m]; ω φ κ [%s]; max |w|: the\n  "
     "largest test statistic of a photo coordinate; check RMS x, y [mm])\n",
     "  (σ̂0: desvio-padrão a posteriori da unidade de peso; X0 Y0 Z0 [m]; ω φ κ [%s]; max |w|: a\n "
     " maior estatística de teste de uma fotocoordenada; EMQ verif. x, y [mm])\n"},
    {"\n==== Summary: %zu photos of the COLMAP model, %d usable ====\n",
     "\n==== Resumo: %zu fotos do modelo do COLMAP, %d utilizáveis ====\n"},
    {"  (matches: used/read; flagged: beyond the critical value or removed; σ̂0: a-posteriori std "
     "dev\n  of unit weight; ΔC: distance of the projection centre from the stored one [model "
     "units];\n  Δrot: angle of the rotation from the stored one [%s])\n",
     "  (corresp.: usadas/lidas; marcadas: além do valor crítico ou removidas; σ̂0: desvio-padrão "
     "a\n  posteriori da unidade de peso; ΔC: distância do centro de projeção ao armazenado "
     "[unidades do modelo];\n  Δrot: ângulo da rotação em relação à armazenada [%s])\n"},
    {"photo", "foto"},
    {"matches", "corresp."},
    {"flagged", "marcadas"},
    {"not solved", "não resolvida"},
    {"\nCOLMAP pose of image %u (cam_from_world: X_cam = R(qvec)·X + tvec)\n",
     "\nPose do COLMAP da imagem %u (cam_from_world: X_cam = R(qvec)·X + tvec)\n"},
    {"  %s qvec = (%.9f, %.9f, %.9f, %.9f), tvec = (%.6f, %.6f, %.6f)\n",
     "  %s qvec = (%.9f, %.9f, %.9f, %.9f), tvec = (%.6f, %.6f, %.6f)\n"},
    {"adjusted", "ajustada"},
    {"  stored   none (the identity: the model had not posed this photo)\n",
     "  armazen. nenhuma (a identidade: o modelo não tinha orientado esta foto)\n"},
    {"  as the camera model %s (± a-posteriori σ̂; px, the coefficients unitless)\n",
     "  como o modelo de câmera %s (± σ̂ a posteriori; px, os coeficientes sem unidade)\n"},
    {"  held", "  fixo"},
    {"  %-5s = %16.9g  held (`estimate f`: fx and fy scale together)\n",
     "  %-5s = %16.9g  fixo (`estimate f`: fx e fy variam juntos)\n"},
    {"  as the camera model %s (± a-priori σ; px, the coefficients unitless)\n",
     "  como o modelo de câmera %s (± σ a priori; px, os coeficientes sem unidade)\n"},
    {"  WARNING: the camera model cannot be inverted at an image corner: its distortion folds "
     "over before it (or, for a fisheye, the corner lies beyond 90°), so the model holds only "
     "over the points (add points near the corners, or estimate fewer coefficients)\n",
     "  ATENÇÃO: o modelo de câmera não pode ser invertido num canto da imagem: sua distorção se "
     "dobra antes dele (ou, numa olho de peixe, o canto fica além de 90°), e o modelo vale só "
     "sobre os pontos (acrescente pontos perto dos cantos, ou estime menos coeficientes)\n"},
    {"  as the file writes it: camera %s\n", "  como o arquivo o escreve: camera %s\n"},
    {"stored  ", "armazen."},
    {"  difference: projection centre %.6g (model units), rotation %s\n",
     "  diferença: centro de projeção %.6g (unidades do modelo), rotação %s\n"},
    {"image", "imagem"},
    {"status", "estado"},
    {"check RMS", "EMQ verif."},
    {"unreadable", "ilegível"},
    {"==== Image %zu of %zu: %s", "==== Imagem %zu de %zu: %s"},
    {" (line %d)", " (linha %d)"},
    {"converged", "convergiu"},
    {"max_iterations", "máximo de iterações"},
    {"diverged", "divergiu"},
    {"singular_normal_matrix", "matriz normal singular"},
    {"collinear_points", "pontos colineares"},
    {"numerical_failure", "falha numérica"},
    {"point_behind_camera", "ponto atrás da câmara"},
    {"camera_below_control", "câmara abaixo dos pontos de apoio"},
    {"    (against the closed-form consensus: the adjustment of all points failed)\n",
     "    (contra o consenso da solução direta: o ajustamento de todos os pontos falhou)\n"},
    {"screening_failed", "detecção de erros interrompida"},
    {"poor_fit", "ajuste inaceitável"},
    {"  %zu point(s) beyond the critical value: one gross blunder spreads over every point of a "
     "least-squares fit, and a systematic error (units, swapped columns, f, the principal point) "
     "flags them all too; --snooping or --robust tell the two apart\n",
     "  %zu ponto(s) além do valor crítico: um erro grosseiro grande se espalha por todos os "
     "pontos de um ajustamento por mínimos quadrados, e um erro sistemático (unidades, colunas "
     "trocadas, f, o ponto principal) também marca todos; --snooping ou --robust distinguem os "
     "dois\n"},
    {"  %zu point(s) beyond the critical value\n", "  %zu ponto(s) além do valor crítico\n"},
    {"ill_conditioned", "mal condicionado"},
    {"coincident_image_points", "fotocoord. coincidentes"},
    {"too_few_points", "pontos insuficientes"},
    {"no_solution", "sem solução"},
    {"invalid_input", "entrada inválida"},
    {"undetermined_parameters", "parâm. indeterminados"},
    {"gimbal_lock", "gimbal lock (φ = ±90°)"},
    {"interior-orientation parameters with similar image effects; more points towards the corners "
     "of the image, or more images, separate them",
     "parâmetros de orientação interior com efeitos semelhantes na imagem; mais pontos nos cantos "
     "da imagem, ou mais imagens, os separam"},
    {"the interior and exterior orientation compensate each other in this geometry; points at more "
     "depths, or an oblique view, separate them",
     "as orientações interior e exterior se compensam nesta geometria; pontos em mais "
     "profundidades, ou uma vista oblíqua, as separam"},
    {"in a near-vertical image a shift of the projection centre along X moves the image almost as "
     "a rotation phi about Y does; only the height differences of the control points and the "
     "angular extent of the image tell them apart",
     "numa imagem quase vertical um deslocamento do centro de projeção ao longo de X move a imagem "
     "quase como uma rotação phi em torno de Y; só as diferenças de altitude dos pontos de apoio e "
     "a extensão angular da imagem os distinguem"},
    {"in a near-vertical image a shift of the projection centre along Y moves the image almost as "
     "a rotation omega about X does; only the height differences of the control points and the "
     "angular extent of the image tell them apart",
     "numa imagem quase vertical um deslocamento do centro de projeção ao longo de Y move a imagem "
     "quase como uma rotação omega em torno de X; só as diferenças de altitude dos pontos de apoio "
     "e a extensão angular da imagem os distinguem"},
    {"the control points cover too small a part of the image, or too narrow a depth range, to "
     "separate these parameters",
     "os pontos de apoio cobrem uma parte pequena demais da imagem, ou um intervalo de "
     "profundidade estreito demais, para separar estes parâmetros"},
    {"the geometry of the control points separates these parameters poorly",
     "a geometria dos pontos de apoio separa mal estes parâmetros"},
    {"%s; σ̂0 = %s; %zu control points; residuals v = F(Xa) − Lb",
     "%s; σ̂0 = %s; %zu pontos de apoio; resíduos v = F(Xa) − Lb"},
    {"undefined (r = 0)", "indefinido (r = 0)"},
    {"not usable: %s", "não utilizável: %s"},
    {"image frame %g × %g mm", "quadro da imagem %g × %g mm"},
    {"extent of the points %g × %g mm (no image line)",
     "extensão dos pontos %g × %g mm (sem linha image)"},
    {"residual of %g mm (vectors drawn %.0f× the image scale)",
     "resíduo de %g mm (vetores desenhados %.0f× a escala da imagem)"},
    {"residual of %g mm = %g px (vectors drawn %.0f× the image scale)",
     "resíduo de %g mm = %g px (vetores desenhados %.0f× a escala da imagem)"},
    {"|%s| > %.2f (beyond critical)", "|%s| > %.2f (além do crítico)"},
    {"removed / off", "removido / desativado"},
    {"check point: d = projected − measured", "ponto de verificação: d = projetada − medida"},
    {"no test (redundancy number 0)", "sem teste (número de redundância 0)"},
    {"stopped without an answer: see the status above",
     "interrompida sem resposta: ver o estado acima"},
    {", from the consensus of the closed-form start", ", a partir do consenso da solução direta"},
    {"%s weights, %d adjustments%s%s: %zu point(s) rejected; the precision is that of a plain "
     "adjustment of the others",
     "pesos %s, %d ajustamentos%s%s: %zu ponto(s) rejeitado(s); a precisão é a de um "
     "ajustamento simples dos demais"},
    {" (the weights did not settle)", " (os pesos não se estabilizaram)"},
    {"%s_%s = %.2f of point %s is beyond the critical value %.2f, but with redundancy %d a "
     "blunder cannot be located: nothing was removed; add control points",
     "%s_%s = %.2f do ponto %s está além do valor crítico %.2f, mas com redundância %d um erro "
     "grosseiro não pode ser localizado: nada foi removido; acrescente pontos de apoio"},
    {"nothing can be tested (no redundancy): nothing removed",
     "nada pode ser testado (sem redundância): nada removido"},
    {"no observation beyond the critical value %.2f: nothing removed",
     "nenhuma observação além do valor crítico %.2f: nada removido"},
    {"%zu point(s) removed%s; no observation of the final adjustment is beyond the critical "
     "value %.2f",
     "%zu ponto(s) removido(s)%s; nenhuma observação do ajustamento final está além do valor "
     "crítico %.2f"},
    {"  id             r_x    r_y     %s_x     %s_y    ∇x [mm]  ∇y [mm]  ext [σ]%s%s\n",
     "  ponto          r_x    r_y     %s_x     %s_y    ∇x [mm]  ∇y [mm]  ext [σ]%s%s\n"},
    {"  id                   X              Y            Z       vX      vY      vZ      σX      "
     "σY      σZ\n",
     "  ponto                X              Y            Z       vX      vY      vZ      σX      "
     "σY      σZ\n"},
    {"  distortion at the image corner (r = %.3f mm): |Δ| = %.1f µm",
     "  distorção no canto da imagem (r = %.3f mm): |Δ| = %.1f µm"},
    {"  distortion at the farthest point (r = %.3f mm): |Δ| = %.1f µm",
     "  distorção no ponto mais afastado (r = %.3f mm): |Δ| = %.1f µm"},
    {" = %.2f px", " = %.2f px"},
    {"  each tested against the value given, p₀: t = (p − p₀)/σ̂, critical value "
     "t(%d; 1 − α/2) = %.3f (α = %g)\n",
     "  cada um testado contra o valor dado, p₀: t = (p − p₀)/σ̂, valor crítico "
     "t(%d; 1 − α/2) = %.3f (α = %g)\n"},
    {"  given %-10.6g t = %8.2f  %s", "  dado  %-10.6g t = %8.2f  %s"},
    {"the photo coordinates are too large to draw",
     "as fotocoordenadas são grandes demais para desenhar"},
    // --steps: the parametric method step by step (Gemael's notation)
    {"\nThe parametric method step by step (La = F(Xa)): angles in radians in the matrices, in "
     "degrees beside the parameters\n",
     "\nO método paramétrico passo a passo (La = F(Xa)): ângulos em radianos nas matrizes, em "
     "graus ao lado dos parâmetros\n"},
    {"\nIteration %zu\n", "\nIteração %zu\n"},
    {"  X0, the parameters of this iteration\n", "  X0, os parâmetros desta iteração\n"},
    {"  L0 = F(X0), Lb, L = L0 − Lb [mm] and A = ∂F/∂X at X0 [mm/m, mm/rad]\n",
     "  L0 = F(X0), Lb, L = L0 − Lb [mm] e A = ∂F/∂X em X0 [mm/m, mm/rad]\n"},
    {"    point    obs            L0             Lb              L",
     "    ponto    obs            L0             Lb              L"},
    {"  P = σ0²·Σ⁻¹ (σ0 = 1), diagonal: p_x, p_y of each point [mm⁻²]\n",
     "  P = σ0²·Σ⁻¹ (σ0 = 1), diagonal: p_x, p_y de cada ponto [mm⁻²]\n"},
    {"  P = σ0²·Σ⁻¹ (σ0 = 1), block-diagonal: the 2×2 block of each point [mm⁻²]\n",
     "  P = σ0²·Σ⁻¹ (σ0 = 1), bloco-diagonal: o bloco 2×2 de cada ponto [mm⁻²]\n"},
    {"  N = AᵀPA\n", "  N = AᵀPA\n"},
    {"  U = AᵀPL\n", "  U = AᵀPL\n"},
    {"  X = −N⁻¹U, the correction\n", "  X = −N⁻¹U, a correção\n"},
    {"  Xa = X0 + X\n", "  Xa = X0 + X\n"},
    {"\nAfter iteration %zu (every correction within the tolerances)\n",
     "\nApós a iteração %zu (todas as correções dentro das tolerâncias)\n"},
    {"\nAfter iteration %zu (the corrections did not fall within the tolerances)\n",
     "\nApós a iteração %zu (as correções não ficaram dentro das tolerâncias)\n"},
    {"  V = AX + L [mm]\n", "  V = AX + L [mm]\n"},
    {"  VᵀPV = %.6f, r = 2n − u = %d, σ̂0² = VᵀPV / r = %.6f\n",
     "  VᵀPV = %.6f, r = 2n − u = %d, σ̂0² = VᵀPV / r = %.6f\n"},
    {"  VᵀPV = %.6f, r = 2n − u = 0: σ̂0² is not defined\n",
     "  VᵀPV = %.6f, r = 2n − u = 0: σ̂0² não é definido\n"},
    {"  ΣXa = σ̂0²·N⁻¹ [m², m·rad, rad²]\n", "  ΣXa = σ̂0²·N⁻¹ [m², m·rad, rad²]\n"},
    {"  ΣXa = σ0²·N⁻¹ (no redundancy: the a-priori σ0² = 1) [m², m·rad, rad²]\n",
     "  ΣXa = σ0²·N⁻¹ (sem redundância: o σ0² a priori = 1) [m², m·rad, rad²]\n"},
    {"  ΣLa = A·ΣXa·Aᵀ, the 2×2 block of each point: σ²x, σxy, σ²y [mm²]\n",
     "  ΣLa = A·ΣXa·Aᵀ, o bloco 2×2 de cada ponto: σ²x, σxy, σ²y [mm²]\n"},
    {"  … %zu points left out (--steps-dir writes every row)\n",
     "  … %zu pontos omitidos (--steps-dir escreve todas as linhas)\n"},
    {"\nThe parametric method step by step: not shown: %s; the steps are those of the plain model "
     "(the six exterior parameters, fixed control, no distortion)\n",
     "\nO método paramétrico passo a passo: não mostrado: %s; os passos são os do modelo simples "
     "(os seis parâmetros de orientação exterior, pontos de apoio fixos, sem distorção)\n"},
    {"the file gives a lens distortion", "o arquivo dá uma distorção das lentes"},
    {"the file gives a camera model of computer vision (`camera`)",
     "o arquivo dá um modelo de câmera da visão computacional (`camera`)"},
    {"the file fixes or adds parameters (`fix`, `estimate`)",
     "o arquivo fixa ou acrescenta parâmetros (`fix`, `estimate`)"},
    {"the file gives priors", "o arquivo dá injunções a priori"},
    {"the file weights ground coordinates", "o arquivo pondera coordenadas do terreno"},
    {"the adjustment did not start (see the status)", "o ajustamento não começou (veja o estado)"},
    {"no iteration was made (--max-iterations 0)",
     "nenhuma iteração foi feita (--max-iterations 0)"},
    {"\nThe parametric method step by step: not shown: %s\n",
     "\nO método paramétrico passo a passo: não mostrado: %s\n"},
    {"significant", "significativo"},
    {"not significant (could be held at p₀)", "não significativo (poderia ser fixado em p₀)"},
    {"  WARNING: the redundancy r = %d is less than the u = %d unknowns: the self-calibration "
     "rests on few observations; add control points, at more depths and over the whole image\n",
     "  ATENÇÃO: a redundância r = %d é menor que as u = %d incógnitas: a autocalibração se apoia "
     "em poucas observações; acrescente pontos de apoio, em mais profundidades e sobre toda a "
     "imagem\n"},
    {"\nAtmospheric refraction: photo coordinates corrected (standard atmosphere; camera at "
     "%.1f m, ground at %.1f m on average, %s taken as heights above sea level: K = %.2f µrad; "
     "largest correction %.4f mm)\n",
     "\nRefração atmosférica: fotocoordenadas corrigidas (atmosfera padrão; câmera a %.1f m, "
     "terreno a %.1f m em média, %s tomadas como altitudes acima do nível do mar: K = %.2f "
     "µrad; maior correção %.4f mm)\n"},
    {"Z", "Z"},
    {"the CRS's heights", "as altitudes do SRC"},
    {"Ground frame: the local east-north-up frame at latitude %.8f°, longitude %.8f°, "
     "ellipsoidal height %.3f m (the centroid of the control; crs %s): the approximation, the "
     "exterior orientation and the ground coordinates below are in it; the projection centre in "
     "the CRS is at the end\n\n",
     "Referencial do terreno: o sistema geodésico local leste-norte-cima na latitude %.8f°, "
     "longitude %.8f°, altitude elipsoidal %.3f m (o centroide do apoio; crs %s): a aproximação, "
     "a orientação exterior e as coordenadas do terreno abaixo estão nele; o centro perspectivo "
     "no SRC está no fim\n\n"},
    {"  Heading, pitch, roll relative to the same frame (as above: forward = image +y, right = "
     "image +x, down = the viewing direction)\n",
     "  Rumo, arfagem, rolamento em relação ao mesmo sistema (como acima: frente = +y da imagem, "
     "direita = +x da imagem, baixo = a direção de visada)\n"},
    {"\nIn the coordinate reference system\n", "\nNo sistema de referência de coordenadas\n"},
    {"  CRS            %s (crs %s%s%s)\n", "  SRC            %s (crs %s%s%s)\n"},
    {"  heights        %s\n", "  altitudes      %s\n"},
    {"  Projection centre (σ along east, north, up [m])\n",
     "  Centro perspectivo (σ ao longo de leste, norte, cima [m])\n"},
    {"  Attitude relative to the local level frame at the projection centre (east, north, up "
     "along the ellipsoidal normal)\n",
     "  Atitude em relação ao sistema local horizontal no centro perspectivo (leste, norte, cima "
     "ao longo da normal ao elipsoide)\n"},
    {"  Attitude relative to the map grid (grid east, grid north, up at the projection centre; "
     "meridian convergence γ = %.6f°, the azimuth of grid north from true north)\n",
     "  Atitude em relação à quadrícula do mapa (leste e norte da quadrícula, cima no centro "
     "perspectivo; convergência meridiana γ = %.6f°, o azimute do norte da quadrícula a partir "
     "do norte verdadeiro)\n"},
    {"  (with `crs`: X0 Y0 Z0 in the CRS, along its axes; ω φ κ relative to its map grid, or "
     "to the local level frame for latitude and longitude)\n",
     "  (com `crs`: X0 Y0 Z0 no SRC, ao longo dos seus eixos; ω φ κ em relação à sua "
     "quadrícula, ou ao sistema local horizontal para latitude e longitude)\n"},
};

inline const char* tr(const char* english) {
  if (!style().portuguese) return english;
  static const std::unordered_map<std::string_view, const char*> table = [] {
    std::unordered_map<std::string_view, const char*> t;
    for (const auto& entry : kPortuguese) t.emplace(entry[0], entry[1]);
    return t;
  }();
  const auto it = table.find(english);
  if (it != table.end()) return it->second;
  // A text without its translation: say so under RESECT_STRICT_LANG (the tests set it).
  if (std::getenv("RESECT_STRICT_LANG") != nullptr)
    std::fprintf(stderr, "resect: no Portuguese text for \"%s\"\n", english);
  return english;
}

}  // namespace resect
