// Fluid fields. p is the kinematic dynamic pressure (p_total/rho - g.x):
// the hydrostatic head never enters the fluid equation, and the particles
// get it back as buoyancy through their pressure-gradient force.

Info<< "Reading field p\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

// The coupling exists only if the case asks for it: a single-phase case
// carries no couplingProperties and runs exactly OpenFOAM's PIMPLE algorithm
IOobject couplingIO
(
    "couplingProperties", runTime.constant(), mesh,
    IOobject::MUST_READ_IF_MODIFIED, IOobject::NO_WRITE
);
const bool coupled = couplingIO.typeHeaderOk<IOdictionary>(true);
autoPtr<IOdictionary> couplingDict;
if (coupled)
{
    couplingDict.reset(new IOdictionary(couplingIO));
}

// Fluid volume fraction: 1 unless particles say otherwise
const wordList voidfractionTypes(exchangeTypes(mesh));
IOobject voidfractionIO
(
    "voidfraction", runTime.timeName(), mesh, IOobject::MUST_READ,
    coupled ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
);
autoPtr<volScalarField> voidfractionPtr;
if (voidfractionIO.typeHeaderOk<volScalarField>(true))
{
    voidfractionPtr.reset(new volScalarField(voidfractionIO, mesh));
}
else
{
    voidfractionIO.readOpt() = IOobject::NO_READ;
    voidfractionPtr.reset
    (
        new volScalarField
        (
            voidfractionIO, mesh, dimensionedScalar("one", dimless, 1.0), voidfractionTypes
        )
    );
}
volScalarField& voidfraction = voidfractionPtr();
voidfraction.oldTime();

#include "createPhi.H"

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

singlePhaseTransportModel laminarTransport(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, laminarTransport)
);

#include "createMRF.H"
#include "createFvOptions.H"

// The coupling: LIGGGHTS, models and exchange fields
vector gravity(Zero);
autoPtr<demCoupling> coupling;
vansForm form = vansForm::A;
bool ddtVoidfraction = false;
if (coupled)
{
    uniformDimensionedVectorField g
    (
        IOobject("g", runTime.constant(), mesh, IOobject::MUST_READ, IOobject::NO_WRITE)
    );
    gravity = g.value();
    const scalar rhoF = couplingDict().get<scalar>("rhoFluid");
    const scalar nuF = gAverage(laminarTransport.nu()().primitiveField());
    coupling.reset
    (
        new demCoupling
        (
            couplingDict(), U, phi, p, voidfraction, MRF, gravity, rhoF, rhoF*nuF
        )
    );
    form = coupling->form();
    ddtVoidfraction = couplingDict().getOrDefault<bool>("ddtVoidfraction", true);
}

// Model A carries the pressure on both phases (-eps grad p), model B on the
// fluid alone (-grad p): the weight of grad p in the momentum equation
const volScalarField unity
(
    IOobject("unity", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    voidfractionTypes
);
const volScalarField& pressureWeight = form == vansForm::A ? voidfraction : unity;

stabilityMonitor monitor
(
    coupled ? static_cast<const dictionary&>(couplingDict()) : pimple.dict()
);
