#pragma once
// The library's messages in Portuguese (--lang pt): Report::message and notes, a screening's
// and a simulation's message. The library writes them in English, with numbers, point names
// and other messages inside; each pattern below is such a message with "{}" for every part that
// varies. tr_message() finds the pattern a message fits and writes its Portuguese, each part
// translated in turn when it is itself a message (a cause inside a diagnosis, a tail ": …"),
// else as it is (a number, a point id). A message that fits no pattern whole is translated
// clause by clause ("; " joins the causes of a weak geometry).

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "text.hpp"

namespace resect {

/// {English, Portuguese}: the same "{}" in the same order. Tried in order: the first that fits
/// the whole message is used, so a pattern comes before any more general one it would be
/// taken for ("point {}" last).
inline const char* const kPortugueseMessages[][2] = {
    // parts that follow a message: the tail after ": " or "; "
    {": {}", ": {}"},
    {"; {}", "; {}"},
    // refraction (the CLI's refusal of heights outside the standard atmosphere's formula)
    {"`refraction standard` (line {}) is the earth's atmosphere, and `{}` is not on the earth",
     "`refraction standard` (linha {}) é a atmosfera da Terra, e `{}` não está na Terra"},
    {"`refraction standard` (line {}): {} lies {} m below sea level, where the standard "
     "atmosphere's formula does not hold (it takes heights above sea level)",
     "`refraction standard` (linha {}): {} está {} m abaixo do nível do mar, onde a fórmula da "
     "atmosfera padrão não vale (ela toma altitudes acima do nível do mar)"},
    {"`refraction standard` (line {}): the camera at {} m is not above {} (at {} m) within the "
     "standard atmosphere's 30 km: the formula does not hold",
     "`refraction standard` (linha {}): a câmera a {} m não está acima do {} (a {} m) dentro "
     "dos 30 km da atmosfera padrão: a fórmula não vale"},
    // diagnosis of an adjustment
    {"converged after {}", "convergiu após {}"},
    {"converged, but {}", "convergiu, mas {}"},
    {"the normal matrix is ill-conditioned (condition number {}): {}",
     "a matriz normal é mal condicionada (número de condição {}): {}"},
    {"the control points determine the pose only weakly, though none of the usual causes "
     "applies (points nearly on a line, the danger cylinder of three points, a flat field seen "
     "square-on, a narrow bundle): check the points' identification, or add control points",
     "os pontos de apoio determinam a orientação só fracamente, embora nenhuma das causas usuais "
     "se aplique (pontos quase alinhados, o cilindro perigoso de três pontos, um terreno plano "
     "visto de frente, um feixe estreito): verifique a identificação dos pontos, ou acrescente "
     "pontos de apoio"},
    {"{} is behind the camera at the solution (Qz ≥ 0): check the approximation, the sign of f "
     "and the point's identification",
     "{} está atrás da câmara na solução (Qz ≥ 0): verifique a aproximação, o sinal de f e a "
     "identificação do ponto"},
    {"{} gives a non-finite photo coordinate after {}: it lies in the plane of the projection "
     "centre parallel to the image (Qz = 0), or the values overflow",
     "{} dá uma fotocoordenada não finita após {}: está no plano do centro de projeção paralelo à "
     "imagem (Qz = 0), ou os valores transbordam"},
    {"a non-finite value appeared after {} (overflow)",
     "um valor não finito apareceu após {} (transbordamento)"},
    {"did not converge in {}", "não convergiu em {}"},
    {"the last correction was {} m and {} rad", "a última correção foi de {} m e {} rad"},
    {"the geometry is weak: {}", "a geometria é fraca: {}"},
    {"vᵀPv grew in {} (to {}); the approximation is probably too far from the solution",
     "vᵀPv cresceu em {} (até {}); a aproximação provavelmente está longe demais da solução"},
    {"the normal matrix is singular (reciprocal condition number {}, limit {}): {}",
     "a matriz normal é singular (recíproco do número de condição {}, limite {}): {}"},
    {"the control points do not determine all six parameters, though none of the usual causes "
     "applies (points nearly on a line, the danger cylinder of three points, a flat field seen "
     "square-on, a narrow bundle): check for duplicated or misidentified points",
     "os pontos de apoio não determinam os seis parâmetros, embora nenhuma das causas usuais se "
     "aplique (pontos quase alinhados, o cilindro perigoso de três pontos, um terreno plano visto "
     "de frente, um feixe estreito): procure pontos duplicados ou mal identificados"},
    {"phi = {}° is within {}° of ±90°, where omega and kappa turn about the same axis: the "
     "omega-phi-kappa angles are singular there (gimbal lock), so the normal matrix is {}. The "
     "image's attitude itself is determined; only these angles cannot express it. Rotate the "
     "ground coordinates (e.g. by 90° about Z: X' = Y, Y' = −X) so that phi is far from ±90°",
     "phi = {}° está a {}° de ±90°, onde omega e kappa giram em torno do mesmo eixo: os ângulos "
     "omega-phi-kappa são singulares ali (gimbal lock), e a matriz normal é {}. A atitude da "
     "imagem em si está determinada; só estes ângulos não a podem exprimir. Gire as coordenadas "
     "do terreno (p. ex. de 90° em torno de Z: X' = Y, Y' = −X) para que phi fique longe de ±90°"},
    {"singular at the approximation", "singular na aproximação"},
    {"(nearly) singular", "(quase) singular"},
    {"the adjustment converged to a camera {} m below the lowest control point, looking up {} "
     "(omega = {}°, phi = {}°): with Z the height that is the mirror image of the true pose, "
     "which swapped columns give — check the order of X Y Z (E and N swapped?) and of x y "
     "(column and row swapped?), and the sign of the photo coordinates. For upward-looking work, "
     "or a ground frame whose Z is not the height, write `allow upward_view` (library: "
     "Options::allow_upward_view)",
     "o ajustamento convergiu para uma câmara {} m abaixo do ponto de apoio mais baixo, olhando "
     "para cima {} (omega = {}°, phi = {}°): sendo Z a altitude, é a imagem especular da "
     "orientação verdadeira, que colunas trocadas dão — verifique a ordem de X Y Z (E e N "
     "trocados?) e de x y (coluna e linha trocadas?), e o sinal das fotocoordenadas. Para "
     "trabalhos olhando para cima, ou um referencial do terreno cujo Z não é a altitude, escreva "
     "`allow upward_view` (biblioteca: Options::allow_upward_view)"},
    {"more than 45°", "mais de 45°"},
    {"at the underside of their nearly horizontal field",
     "para a face inferior do seu terreno quase horizontal"},
    // the causes of a weak geometry
    {"the control points lie nearly on a line (their width across it is {} of their length, "
     "√(λ2/λ1) of their scatter matrix), so the rotation about that line is barely determined: "
     "add control points off the line",
     "os pontos de apoio estão quase alinhados (sua largura transversal é {} do seu comprimento, "
     "√(λ2/λ1) da sua matriz de dispersão), e a rotação em torno dessa linha mal é determinada: "
     "acrescente pontos de apoio fora da linha"},
    {"the camera is {} m from the danger cylinder through the three control points (the "
     "cylinder through their circle, of radius {} m, its axis perpendicular to their plane: {} "
     "of the radius), where a resection from three points is indeterminate: add a control point "
     "off that circle",
     "a câmara está a {} m do cilindro perigoso dos três pontos de apoio (o cilindro pela sua "
     "circunferência, de raio {} m, com o eixo perpendicular ao seu plano: {} do raio), onde a "
     "ressecção por três pontos é indeterminada: acrescente um ponto de apoio fora dessa "
     "circunferência"},
    {"too few points for the self-calibration: {} points leave a redundancy of {} for {} "
     "interior parameters (fewer than twice as many): add control points over the whole image, "
     "or estimate fewer parameters",
     "pontos de menos para a autocalibração: {} pontos deixam uma redundância de {} para {} "
     "parâmetros de orientação interior (menos que o dobro): acrescente pontos de apoio sobre "
     "toda a imagem, ou estime menos parâmetros"},
    {"the control points are flat (relief {} of their extent) and one image of a plane "
     "determines eight parameters (a homography), not the six of the pose and f, x0, y0: fix f "
     "or the principal point, or add control points at other heights",
     "os pontos de apoio são planos (relevo de {} da sua extensão) e uma imagem de um plano "
     "determina oito parâmetros (uma homografia), não os seis da orientação exterior mais f, x0, "
     "y0: fixe f ou o ponto principal, ou acrescente pontos de apoio em outras altitudes"},
    {"the control points are flat (relief {} of their extent) and seen square-on (the optical "
     "axis {}° from their normal), where f and the distance to them scale the image alike, and a "
     "shift of the principal point moves it as a shift of the camera does: fix f, x0 and y0, or "
     "add control points at other heights or an oblique view",
     "os pontos de apoio são planos (relevo de {} da sua extensão) e vistos de frente (o eixo "
     "óptico a {}° da sua normal), onde f e a distância até eles escalam a imagem do mesmo modo, "
     "e um deslocamento do ponto principal a move como um deslocamento da câmara: fixe f, x0 e "
     "y0, ou acrescente pontos de apoio em outras altitudes ou uma vista oblíqua"},
    {"the rays to the control points lie within {}° of their mean direction (a narrow bundle), "
     "where a shift of the camera and a rotation of the image move the photo points alike: add "
     "priors of the position or the attitude, or control points at other depths",
     "os raios até os pontos de apoio estão a menos de {}° da sua direção média (um feixe "
     "estreito), onde um deslocamento da câmara e uma rotação da imagem movem os pontos da foto "
     "do mesmo modo: acrescente injunções a priori da posição ou da atitude, ou pontos de apoio "
     "em outras profundidades"},
    // self-calibration refused
    {"self-calibration refused: {} and {} cannot be separated by this geometry (the normal "
     "matrix is singular; their design columns correlate at {}): {}",
     "autocalibração recusada: {} e {} não podem ser separados por esta geometria (a matriz "
     "normal é singular; suas colunas na matriz A correlacionam-se a {}): {}"},
    {"self-calibration refused: {} and {} correlate at ρ = {} (limit {}): the geometry cannot "
     "tell them apart; {}",
     "autocalibração recusada: {} e {} correlacionam-se a ρ = {} (limite {}): a geometria não os "
     "distingue; {}"},
    {"the numerator's and the denominator's coefficient of the same power of r ({}, {}) have "
     "opposite design columns where the distortion is small (at a start without distortion, "
     "always): start from a calibration's values, or hold one of them",
     "os coeficientes do numerador e do denominador da mesma potência de r ({}, {}) têm colunas "
     "opostas na matriz A onde a distorção é pequena (num início sem distorção, sempre): parta "
     "dos valores de uma calibração, ou fixe um deles"},
    {"vᵀPv grew from {} to {} before the normal matrix became singular: the start (approx, and "
     "the interior orientation given) is probably too far from the solution",
     "vᵀPv cresceu de {} a {} antes de a matriz normal se tornar singular: o início (approx, e a "
     "orientação interior dada) está provavelmente longe demais da solução"},
    {"WARNING: the adjusted camera model cannot be inverted at {} of the {} points (first: point "
     "{}): its "
     "distortion folds over among the measured points, which no lens does; hold some "
     "coefficients, or start from a calibration's values",
     "ATENÇÃO: o modelo de câmera ajustado não pode ser invertido em {} dos {} pontos (o primeiro: "
     "ponto {}): "
     "sua distorção se dobra entre os pontos medidos, o que nenhuma lente faz; fixe alguns "
     "coeficientes, ou parta dos valores de uma calibração"},
    {"fix one of them, or add control points at other depths or an oblique view",
     "fixe um deles, ou acrescente pontos de apoio em outras profundidades ou uma vista "
     "oblíqua"},
    // the checks before the adjustment
    {"the coordinates are too large: their sums overflow",
     "as coordenadas são grandes demais: suas somas transbordam"},
    {"the ground points are collinear (or coincide): the rotation about their line is not "
     "determined; add a control point off the line",
     "os pontos do terreno são colineares (ou coincidem): a rotação em torno da sua linha não é "
     "determinada; acrescente um ponto de apoio fora da linha"},
    {"all photo points are at one place (within {} mm): they determine no orientation; check "
     "the photo coordinates",
     "todos os pontos da foto estão num só lugar (a menos de {} mm): não determinam orientação "
     "alguma; verifique as fotocoordenadas"},
    {"the principal distance f must be a finite number > 0 [mm]",
     "a distância principal f deve ser um número finito > 0 [mm]"},
    {"the principal point x0, y0 must be finite [mm]",
     "o ponto principal x0, y0 deve ser finito [mm]"},
    {"the standard deviations of the photo coordinates must be within [1e-9, 1e9] [mm]",
     "os desvios-padrão das fotocoordenadas devem estar em [1e-9, 1e9] [mm]"},
    {"the distortion coefficients must be finite numbers",
     "os coeficientes de distorção devem ser números finitos"},
    {"the standard deviations of the ground coordinates must be 0 (fixed) or within [1e-9, 1e9] "
     "[m]",
     "os desvios-padrão das coordenadas do terreno devem ser 0 (fixas) ou estar em [1e-9, 1e9] "
     "[m]"},
    {"the prior on {} needs a standard deviation within [1e-9, 1e9] (to hold a parameter, fix "
     "it)",
     "a injunção a priori de {} precisa de um desvio-padrão em [1e-9, 1e9] (para manter um "
     "parâmetro, fixe-o)"},
    {"every parameter is fixed: there is nothing to adjust",
     "todos os parâmetros estão fixos: não há nada a ajustar"},
    {"at least 3 control points are needed, and 2n + priors >= u unknowns (2n = {} "
     "observations, {} priors, {} unknowns): the problem is underdetermined",
     "são necessários ao menos 3 pontos de apoio, e 2n + injunções >= u incógnitas (2n = {} "
     "observações, {} injunções, {} incógnitas): o problema é indeterminado"},
    {"check {} has a coordinate that is not a finite number",
     "{} (de verificação) tem uma coordenada que não é um número finito"},
    {"{} has a coordinate that is not a finite number",
     "{} tem uma coordenada que não é um número finito"},
    {"{} has a weight factor that is not finite and > 0",
     "{} tem um fator de peso que não é finito e > 0"},
    {"{} has a standard deviation of its photo coordinates that is not within [1e-9, 1e9]",
     "{} tem um desvio-padrão das fotocoordenadas fora de [1e-9, 1e9]"},
    {"{} has a correlation rxy of its photo coordinates that is not in (-1, 1)",
     "{} tem uma correlação rxy das fotocoordenadas fora de (-1, 1)"},
    {"{} has a standard deviation of its ground coordinates that is not 0 or within [1e-9, 1e9]",
     "{} tem um desvio-padrão das coordenadas do terreno que não é 0 nem está em [1e-9, 1e9]"},
    {"the approximation has a value that is not a finite number",
     "a aproximação tem um valor que não é um número finito"},
    {"the parameter {} is fixed, which holds it at the approximation: give one",
     "o parâmetro {} está fixo, o que o mantém no valor aproximado: dê uma aproximação "
     "(`approx`)"},
    // the closed-form start and the alternatives
    {"no triple of points has a P3P solution: check the photo coordinates, f and the point "
     "identification",
     "nenhum trio de pontos tem solução P3P: verifique as fotocoordenadas, f e a identificação "
     "dos pontos"},
    {"no closed-form start is confirmed by a fourth point within the inlier threshold, and no "
     "adjustment from the candidates converged: check the photo coordinates, f and the point "
     "identification",
     "nenhuma solução direta é confirmada por um quarto ponto dentro do limiar, e nenhum "
     "ajustamento a partir das candidatas convergiu: verifique as fotocoordenadas, f e a "
     "identificação dos pontos"},
    {"the closed-form start was not confirmed by a fourth point within the inlier threshold; "
     "the adjustment from the best candidate converged",
     "a solução direta não foi confirmada por um quarto ponto dentro do limiar; o ajustamento a "
     "partir da melhor candidata convergiu"},
    {"the adjustment from the given approximation ended at vᵀPv = {}; the closed-form start was "
     "used instead",
     "o ajustamento a partir da aproximação dada terminou em vᵀPv = {}; usou-se a solução direta "
     "em seu lugar"},
    {"the adjustment from the given approximation failed ({}); the closed-form start was used "
     "instead",
     "o ajustamento a partir da aproximação dada falhou ({}); usou-se a solução direta em seu "
     "lugar"},
    {"ambiguous: {} other minimum(s) with vᵀPv within a factor {} of the best (listed as "
     "alternatives); few points, or nearly planar ones, allow more than one orientation",
     "ambíguo: {} outro(s) mínimo(s) com vᵀPv até {} vezes o do melhor (listados como "
     "alternativas); poucos pontos, ou pontos quase planos, admitem mais de uma orientação"},
    {"{} other exact solution(s) of the three points (listed as alternatives)",
     "{} outra(s) solução(ões) exata(s) dos três pontos (listadas como alternativas)"},
    {"planar ambiguity: the control points are nearly flat, and the other pose of their "
     "two-fold ambiguity fits better (vᵀPv {} against {} from the start): it is the answer, the "
     "start's minimum is listed as an alternative",
     "ambiguidade planar: os pontos de apoio são quase planos, e a outra orientação da sua "
     "ambiguidade dupla se ajusta melhor (vᵀPv {} contra {} a partir da aproximação): é a "
     "resposta, e o mínimo da aproximação é listado como alternativa"},
    {"planar ambiguity: the control points are nearly flat, and the other pose of their "
     "two-fold ambiguity is a minimum too (vᵀPv {} against {}), listed as an alternative",
     "ambiguidade planar: os pontos de apoio são quase planos, e a outra orientação da sua "
     "ambiguidade dupla também é um mínimo (vᵀPv {} contra {}), listado como alternativa"},
    {"planar ambiguity not checked: the control points are nearly flat and seen obliquely "
     "through a narrow bundle, where a second pose may fit as well, but the other pose moves "
     "every parameter and some are fixed (`fix`): adjust without `fix` to compare",
     "ambiguidade planar não verificada: os pontos de apoio são quase planos e vistos "
     "obliquamente por um feixe estreito, onde uma segunda orientação pode se ajustar igualmente "
     "bem, mas a outra orientação move todos os parâmetros e alguns estão fixos (`fix`): ajuste "
     "sem `fix` para comparar"},
    {"WARNING: the data cannot tell the answer from an alternative (X0 = {} m, Y0 = {} m): their "
     "vᵀPv differ by {}, less than χ²(0.95; 1) = {}. The orientation is ambiguous: add control "
     "points off the plane, or over a wider part of the image",
     "ATENÇÃO: os dados não distinguem a resposta de uma alternativa (X0 = {} m, Y0 = {} m): "
     "seus vᵀPv diferem de {}, menos que χ²(0.95; 1) = {}. A orientação é ambígua: acrescente "
     "pontos de apoio fora do plano, ou sobre uma parte maior da imagem"},
    // a fit spoilt by blunders or a systematic error, and the limits of screening
    {"vᵀPv = {} is more than {} times the 99.9 % bound χ²({}) = {} (σ̂0 = {}){}",
     "vᵀPv = {} é mais de {} vezes o limite de 99.9 % χ²({}) = {} (σ̂0 = {}){}"},
    {"dragged away{}", "foi arrastado para longe{}"},
    {"the photo residuals' scale (no σ given: σ̂0 of the unit weights) {} mm is {} % of the "
     "photo's extent ({} mm from the principal point to the farthest point): no photo is "
     "measured that poorly{}",
     "a escala dos resíduos da foto (sem σ dado: σ̂0 dos pesos unitários), {} mm, é {} % da "
     "extensão da foto ({} mm do ponto principal ao ponto mais afastado): nenhuma foto é medida "
     "tão mal{}"},
    {"gross blunders (--snooping, --robust) or a systematic error (check the units, swapped "
     "columns, f and the principal point)",
     "erros grosseiros (--snooping, --robust) ou um erro sistemático (verifique as unidades, "
     "colunas trocadas, f e o ponto principal)"},
    {"the best pose from three points agrees with {} of {} points{}",
     "a melhor orientação a partir de três pontos concorda com {} de {} pontos{}"},
    {"a systematic error, not blunders: check the units (mm or px, the pixel size), swapped "
     "columns (E and N, x and y), f and the principal point",
     "um erro sistemático, não erros grosseiros: verifique as unidades (mm ou px, o tamanho do "
     "pixel), colunas trocadas (E e N, x e y), f e o ponto principal"},
    {", and those fit their own adjustment about as badly: an error common to every point, a "
     "systematic error — check the units, swapped columns (E and N, x and y), f and the "
     "principal point (give `sigma` if the measurements really are that coarse)",
     ", e esses se ajustam quase tão mal no seu próprio ajustamento: um erro comum a todos os "
     "pontos, um erro sistemático — verifique as unidades, colunas trocadas (E e N, x e y), f e "
     "o ponto principal (dê `sigma` se as medições forem de fato tão grosseiras)"},
    {", and those fit their own adjustment about as badly: an error common to every point — σ "
     "too small by about σ̂0 (give the measurements' real σ), a prior or weighted ground control "
     "that is off, or a systematic error (the units, swapped columns, f, the principal point)",
     ", e esses se ajustam quase tão mal no seu próprio ajustamento: um erro comum a todos os "
     "pontos — σ pequeno demais por um fator de cerca de σ̂0 (dê o σ real das medições), uma "
     "injunção a priori ou um ponto de apoio ponderado errado, ou um erro sistemático (as "
     "unidades, colunas trocadas, f, o ponto principal)"},
    {" (outside it: {}), and those fit their own adjustment more than 3 times better (RMS) than "
     "this one: gross blunders — check those points, or remove them with --snooping or --robust "
     "(library: data_snooping(), robust_adjustment())",
     " (fora dele: {}), e esses se ajustam no seu próprio ajustamento mais de 3 vezes melhor "
     "(RMS) que neste: erros grosseiros — verifique esses pontos, ou remova-os com --snooping ou "
     "--robust (biblioteca: data_snooping(), robust_adjustment())"},
    {"{}, … ({} in all)", "{}, … ({} ao todo)"},
    {"the final adjustment of {} points converged, but {}",
     "o ajustamento final de {} pontos convergiu, mas {}"},
    {"{} stopped: the best pose from three points agrees with {} of {} points only (the "
     "consensus of the closed-form start): {}",
     "{} parou: a melhor orientação a partir de três pontos concorda com apenas {} de {} pontos "
     "(o consenso da solução direta): {}"},
    {"{} stopped: it would remove {} of {} points, more than the {} it may (max_removed_share "
     "{}): so many points that do not fit are more than blunders usually are: a systematic "
     "error, the wrong minimum, or more blunders than screening can safely remove — check the "
     "units, swapped columns (E and N, x and y), f, the principal point and the point "
     "identification (--max-removed-share allows more)",
     "{} parou: removeria {} de {} pontos, mais que os {} permitidos (max_removed_share {}): "
     "tantos pontos que não se ajustam são mais do que costumam ser os erros grosseiros: um erro "
     "sistemático, o mínimo errado, ou mais erros grosseiros do que a depuração pode remover com "
     "segurança — verifique as unidades, colunas trocadas (E e N, x e y), f, o ponto principal e "
     "a identificação dos pontos (--max-removed-share permite mais)"},
    {"data snooping", "a detecção de erros grosseiros (data snooping)"},
    {"robust estimation", "a estimação robusta"},
    {"the adjustment failed after removing {} point(s): {}",
     "o ajustamento falhou após a remoção de {} ponto(s): {}"},
    {"nothing can be tested (no redundancy): nothing removed",
     "nada pode ser testado (sem redundância): nada removido"},
    {"no observation beyond the critical value {}: nothing removed",
     "nenhuma observação além do valor crítico {}: nada removido"},
    {"removed {} point(s); no observation of the final adjustment is beyond the critical value "
     "{}",
     "{} ponto(s) removido(s); nenhuma observação do ajustamento final está além do valor "
     "crítico {}"},
    {"robust estimation without an a-priori σ takes the scale of the residuals from their "
     "median (robust_scale()), which needs at least {} points; there are {}: give `sigma` (the "
     "measurements' standard deviation), or use data snooping (--snooping), which tests by "
     "Pope's τ with the data's own σ̂0",
     "a estimação robusta sem σ a priori toma a escala dos resíduos da sua mediana "
     "(robust_scale()), o que requer ao menos {} pontos; há {}: dê `sigma` (o desvio-padrão das "
     "medições), ou use a detecção de erros grosseiros (--snooping), que testa pelo τ de Pope com "
     "o σ̂0 dos próprios dados"},
    {"robust estimation: the weighted adjustment failed: {}",
     "estimação robusta: o ajustamento ponderado falhou: {}"},
    {"robust estimation: the final adjustment without the {} rejected point(s) failed: {}",
     "estimação robusta: o ajustamento final sem o(s) {} ponto(s) rejeitado(s) falhou: {}"},
    {"robust estimation: the final adjustment failed: {}",
     "estimação robusta: o ajustamento final falhou: {}"},
    {"robust estimation ended with {} point(s) still beyond the critical value in the plain "
     "adjustment of the {} points it kept: the weights did not isolate the blunders; try data "
     "snooping, or check the data",
     "a estimação robusta terminou com {} ponto(s) ainda além do valor crítico no ajustamento "
     "simples dos {} pontos mantidos: os pesos não isolaram os erros grosseiros; tente a "
     "detecção de erros grosseiros (--snooping), ou verifique os dados"},
    {"an approximation is needed for this scalar type",
     "uma aproximação é necessária para este tipo escalar"},
    // simulation
    {"fewer than 2 of the simulated adjustments were usable",
     "menos de 2 dos ajustamentos simulados foram utilizáveis"},
    {"at least 2 runs are needed", "são necessárias ao menos 2 realizações"},
    {"{} of {} simulated adjustments usable", "{} de {} ajustamentos simulados utilizáveis"},
    {"not simulated", "não simulado"},
    {"not solved", "não resolvido"},
    {"the adjustment is not usable: {}", "o ajustamento não é utilizável: {}"},
    // a count of iterations (count_of())
    {"{} consecutive iterations", "{} iterações consecutivas"},
    {"{} consecutive iteration", "{} iteração consecutiva"},
    {"{} iterations", "{} iterações"},
    {"{} iteration", "{} iteração"},
    // how a message names a point (describe_point())
    {"point {} (line {})", "ponto {} (linha {})"},
    {"point {}", "ponto {}"},
};

namespace detail {

/// Whether `text` matches `pattern` from its segment `seg` on, the text's part before it
/// ending at `at`: each "{}" takes the shortest part that lets the rest match (trying longer
/// ones on failure); *parts receives them.
inline bool match_from(const std::vector<std::string_view>& segs, std::size_t seg,
                       std::string_view text, std::size_t at,
                       std::vector<std::string_view>* parts) {
  if (seg == segs.size()) return at == text.size();
  const std::string_view s = segs[seg];
  if (seg + 1 == segs.size()) {  // the last literal ends the text
    if (text.size() < at + s.size() || text.substr(text.size() - s.size()) != s) return false;
    parts->push_back(text.substr(at, text.size() - s.size() - at));
    return true;
  }
  for (std::size_t k = text.find(s, at); k != std::string_view::npos; k = text.find(s, k + 1)) {
    parts->push_back(text.substr(at, k - at));
    if (match_from(segs, seg + 1, text, k + s.size(), parts)) return true;
    parts->pop_back();
  }
  return false;
}

/// The literals of a pattern between its "{}" (one more than there are "{}").
inline std::vector<std::string_view> segments(std::string_view pattern) {
  std::vector<std::string_view> segs;
  std::size_t from = 0;
  for (std::size_t k = pattern.find("{}"); k != std::string_view::npos;
       from = k + 2, k = pattern.find("{}", from))
    segs.push_back(pattern.substr(from, k - from));
  segs.push_back(pattern.substr(from));
  return segs;
}

/// Whether `text` is the whole of `pattern`; *parts: what each "{}" stands for.
inline bool matches(std::string_view pattern, std::string_view text,
                    std::vector<std::string_view>* parts) {
  parts->clear();
  const auto segs = segments(pattern);
  if (text.substr(0, segs[0].size()) != segs[0]) return false;
  if (segs.size() == 1) return text == segs[0];
  return match_from(segs, 1, text, segs[0].size(), parts);
}

/// Whether a part is a sentence (three words, apart by spaces, with three letters in a row),
/// which must have its translation, rather than a number, a unit or a point id (`abc-def-ghi`).
inline bool is_sentence(std::string_view s) {
  int words = 0;
  std::size_t run = 0;
  bool counted = false;  // the current word has been counted
  for (char c : s) {
    if (c == ' ') {
      run = 0, counted = false;
      continue;
    }
    run = (c >= 'a' && c <= 'z') ? run + 1 : 0;
    if (run >= 3 && !counted) ++words, counted = true;
  }
  return words >= 3;
}

inline bool translate(std::string_view english, std::string* out);

/// `translation` with each "{}" replaced by the Portuguese of its part (or the part itself);
/// false when a part that is a sentence has no translation.
inline bool fill(std::string_view translation, const std::vector<std::string_view>& parts,
                 std::string* out) {
  bool complete = true;
  out->clear();
  std::size_t from = 0, i = 0;
  for (std::size_t k = translation.find("{}"); k != std::string_view::npos;
       from = k + 2, k = translation.find("{}", from), ++i) {
    out->append(translation.substr(from, k - from));
    if (i >= parts.size()) continue;
    std::string part;
    if (!translate(parts[i], &part)) complete = complete && !is_sentence(parts[i]);
    *out += part;
  }
  out->append(translation.substr(from));
  return complete;
}

/// *out: the Portuguese of a message: whole, by the first pattern whose parts all translate;
/// else clause by clause ("; "), when every clause does (two causes of a weak geometry that
/// begin alike fit one cause's pattern whole, its first part reaching into the second cause);
/// else the first translation found, or the message itself where it fits no pattern. False
/// when a sentence in it is left in English.
inline bool translate(std::string_view english, std::string* out) {
  out->assign(english);
  if (english.empty()) return true;
  std::vector<std::string_view> parts;
  std::string s, partial;
  bool found = false;
  for (const auto& entry : kPortugueseMessages) {
    if (!matches(entry[0], english, &parts)) continue;
    if (fill(entry[1], parts, &s)) return *out = std::move(s), true;
    if (!found) partial = std::move(s), found = true;
  }
  const std::size_t k = english.find("; ");
  if (k != std::string_view::npos) {
    std::string head, tail;
    const bool head_complete = translate(english.substr(0, k), &head);
    const bool tail_complete = translate(english.substr(k + 2), &tail);  // both, either way
    if (head_complete && tail_complete) return *out = head + "; " + tail, true;
    if (!found) partial = head + "; " + tail, found = true;
  }
  if (found) *out = std::move(partial);
  return false;
}

}  // namespace detail

/// A message of the library in the report's language: in English as it is; in Portuguese by
/// the patterns of kPortugueseMessages, what fits none in English (named on stderr under
/// RESECT_STRICT_LANG, which the tests set).
inline std::string tr_message(const std::string& english) {
  if (!style().portuguese || english.empty()) return english;
  std::string out;
  if (!detail::translate(english, &out) && std::getenv("RESECT_STRICT_LANG") != nullptr)
    std::fprintf(stderr, "resect: no Portuguese text for the message \"%s\"\n", english.c_str());
  return out;
}

}  // namespace resect
